// The one translation unit that compiles tinygltf (Debian's libtinygltf-dev
// header). Built here rather than linked from Debian's shared library so that
// it is instrumented with the sanitizers and the fuzzers like our own code.
// Images are never decoded: wavanim needs skins and animations, and keeps
// image bytes as they are (bufferView or uri) when it writes a model back.
// TINYGLTF_NO_STB_IMAGE, TINYGLTF_NO_STB_IMAGE_WRITE, TINYGLTF_NO_EXTERNAL_IMAGE
// and TINYGLTF_USE_CPP14 are set for the whole library (bake/CMakeLists.txt) so
// that every file including tiny_gltf.h sees the same declarations.
#define TINYGLTF_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <tiny_gltf.h>
