# wavanim_viewer.js + .wasm: the browser viewer's WebAssembly module (emcmake
# only; scripts/build_web.sh), an ES module factory `createWavanimViewer`.
# The readers, the codec, the runtime and the poser as the native tools build
# them, behind ViewerSession (viewer_session.h). The tests run it in the
# browser (node 20 cannot fetch() the .wasm by a file path).
add_executable(wavanim_viewer viewer_session.cpp bindings.cpp)
target_link_libraries(wavanim_viewer PRIVATE wavanim::bake wavanim::ik nlohmann_json::nlohmann_json)
target_link_options(wavanim_viewer PRIVATE --bind -sALLOW_MEMORY_GROWTH=1 -sMODULARIZE=1 -sEXPORT_ES6=1
  -sEXPORT_NAME=createWavanimViewer -sEXPORTED_RUNTIME_METHODS=FS -sFILESYSTEM=1 -sENVIRONMENT=web)
wavanim_warnings(wavanim_viewer)
