#ifdef LM_SHADING_GOURAUD
#include <gouraud_fs>
#else
#include <phong_fs>
#endif
