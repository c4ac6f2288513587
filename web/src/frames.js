// A primitive's centred frame F in its own frame G (docs/frames.md): G is the centre of the
// bottom face, z up; F the primitive's centre with G's axes, where three.js centres its box,
// cylinder and sphere geometries. The twin of the engine's Shape::X_GF
// (engine/geometry/shape.hpp); web/test/frames_test.mjs checks the two agree for each kind.
// Returns p_GoFo_G, [x, y, z] in mm; null for a shape that is not a primitive.
export function primitiveCentre(shape) {
  switch (shape.type) {
    case 'box': return [0, 0, shape.size[2] / 2];
    case 'cylinder': return [0, 0, shape.height / 2];
    case 'sphere': return [0, 0, shape.radius];
    default: return null;
  }
}
