//VTK::Light::Impl
#ifndef LM_UNLIT
  {
  // lightmodel: Gouraud: per-vertex light sums, interpolated, picked per side and
  // combined with the colour c per fragment, clamped per fragment.
  vec3 D = ${D};
  vec3 S = ${S};
  vec3 lm_rgb = ${combine};
${finish}
  }
#endif
