// The bundle's entry: the viewer's API as the global OlpViewer (and the studio's view,
// StudioView, for the studio's page), and on a page that carries a scene document
// (window.olpScene) and an element #olp-view, the view itself with the page's glue: the
// report's tables link into the view, and the test hook window.olpView.
import { createView, View, RENDER_MODES } from './viewer.js';
import { Timeline } from './timeline.js';
import { StudioView } from './studio.js';
import { Gizmo } from './gizmo.js';
import { testHook } from './hook.js';
import { startStudio, shortNumbers } from './page.js';

export { createView, View, Timeline, RENDER_MODES, StudioView, Gizmo, testHook, startStudio, shortNumbers };

// Links the report's tables into the view: each finding's row seeks its worst moment, each
// grasp its point, each placement the moment of release (where physics put the part).
function linkReport(view, doc) {
  const seekLink = (text, title, fn) => {
    const a = document.createElement('a');
    a.className = 'olp-seek';
    a.href = '#olp-view';
    a.title = title;
    a.textContent = text;
    a.addEventListener('click', (e) => {
      e.preventDefault();
      fn();
      view.container.scrollIntoView({ behavior: 'smooth', block: 'start' });
    });
    return a;
  };
  const findings = (doc.report && doc.report.findings) || [];
  findings.forEach((f, i) => {
    const row = document.getElementById(`finding-${i + 1}`);
    const cell = row && row.querySelector('td');
    if (cell) cell.append(seekLink('view', `show finding ${i + 1} in the 3D view at t = ${f.t_worst.toFixed(3)} s`, () => view.selectFinding(i)));
  });
  // The clearance chart's markers too.
  document.querySelectorAll('svg#clearance a[href^="#finding-"]').forEach((a) => {
    const i = Number(a.getAttribute('href').slice('#finding-'.length)) - 1;
    if (findings[i]) a.addEventListener('click', (e) => { e.preventDefault(); view.selectFinding(i); view.container.scrollIntoView({ block: 'start' }); });
  });
  const points = (doc.program && doc.program.points) || [];
  const holds = (doc.program && doc.program.holds) || [];
  const pointTime = (n) => points.find((p) => p.number === n)?.t;
  const link = (tableId, timeOf, what) => {
    document.querySelectorAll(`#${tableId} tbody tr`).forEach((row) => {
      const cells = row.querySelectorAll('td');
      const n = Number(cells[0]?.textContent), object = cells[1]?.textContent;
      const t = timeOf(n, object);
      if (t == null) return;
      cells[0].append(seekLink('view', `show the ${what} in the 3D view at t = ${t.toFixed(3)} s`, () => {
        view.pause();
        view.highlight(object ? [object] : []);
        view.seek(t);
      }));
    });
  };
  link('grasps', (n) => pointTime(n), 'grasp');
  // A placement is judged where the part came to rest: just after its release.
  link('placements', (n, object) => {
    const t = pointTime(n);
    if (t == null) return null;
    const h = holds.find((x) => x.object === object && x.t_release != null && Math.abs(x.t_release - t) < 1e-6);
    return h ? h.t_release : t;
  }, 'placement');
}

function start() {
  const doc = window.olpScene;
  const container = document.getElementById('olp-view');
  if (!doc || !container) return;
  const view = createView(container, { controls: true, keys: 'page' });
  view.load(doc);
  window.olpView = testHook(view);
  linkReport(view, doc);
}

if (typeof window !== 'undefined' && typeof document !== 'undefined') {
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
}
