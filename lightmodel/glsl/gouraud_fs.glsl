  // lightmodel: Gouraud: per-vertex light sums, interpolated, picked per side and
  // combined with the colour c per fragment, clamped per fragment.
  vec3 D = gl_FrontFacing ? lm_Df : lm_Db;
  vec3 S = ${S};
  vec3 lm_rgb = ${combine};
${finish}
