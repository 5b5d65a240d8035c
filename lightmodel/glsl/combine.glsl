  // I = c (ka ΣLa·i + ka A + kd D) + ks S with the terms this variant has (clamped by finish_fs);
  // A = Σ La(N) of the hemisphere lights (hemi.glsl). One ladder of terms for both sources of
  // the material:
#ifdef LM_VTK_MATERIAL
  // VTK's per-fragment colours carry c (and the backface property, textures and edges)
#define LM_C(x) (x)
#if defined(LM_AMBIENT) && defined(LM_UNIT_AMBIENT)
#define LM_KALA ambientColor  // Σ La·i is exactly 1 (VTK's lights): ka·La is VTK's ambient colour itself
#elif defined(LM_AMBIENT)
#define LM_KALA (ambientColor * lm_La)
#endif
#define LM_KA ambientColor
#define LM_KD diffuseColor
#define LM_KS specularColor
#else
  // the material as uniforms, times the scalar colour c (lm_c, see color_fs)
#define LM_C(x) lm_c * (x)
#ifdef LM_AMBIENT
#define LM_KALA lm_kaLa
#endif
#ifdef LM_HEMI
#define LM_KA lm_ka
#endif
#ifdef LM_DIFFUSE
#define LM_KD lm_kd
#endif
#ifdef LM_SPECULAR
#define LM_KS lm_ks
#endif
#endif
#ifdef LM_HEMI
#define LM_A (LM_KALA + LM_KA * A)
#else
#define LM_A LM_KALA
#endif
#if defined(LM_AMBIENT) && defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = LM_C(LM_A + LM_KD * D) + LM_KS * S;
#elif defined(LM_AMBIENT) && defined(LM_DIFFUSE)
  vec3 lm_rgb = LM_C(LM_A + LM_KD * D);
#elif defined(LM_AMBIENT) && defined(LM_SPECULAR)
  vec3 lm_rgb = LM_C(LM_A) + LM_KS * S;
#elif defined(LM_AMBIENT)
  vec3 lm_rgb = LM_C(LM_A);
#elif defined(LM_DIFFUSE) && defined(LM_SPECULAR)
  vec3 lm_rgb = LM_C(LM_KD * D) + LM_KS * S;
#elif defined(LM_DIFFUSE)
  vec3 lm_rgb = LM_C(LM_KD * D);
#elif defined(LM_SPECULAR)
  vec3 lm_rgb = LM_KS * S;
#else
  vec3 lm_rgb = vec3(0.0);
#endif
