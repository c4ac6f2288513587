// The test hook of a page's view (window.olpView): what is drawn, read through the view.
export function testHook(view) {
  return {
    ready: view.ready.then(() => true),
    seek: (t) => view.seek(t),
    time: () => view.time(),
    bodies: () => view.bodyNames(),
    pose: (name) => view.pose(name),
    highlighted: () => view.highlighted(),
    view,
  };
}
