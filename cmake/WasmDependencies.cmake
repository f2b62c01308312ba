# The header-only libraries the WebAssembly build (web/wasm) uses, from
# Debian's /usr/include. Emscripten compiles against its own sysroot, so
# /usr/include itself cannot be on the include path (its glibc headers would
# shadow emscripten's libc): a folder of links to just these libraries stands
# in for it, and the targets the native build gets from find_package are
# defined on it.
set(_wasm_include ${CMAKE_BINARY_DIR}/wasm_system_include)
file(MAKE_DIRECTORY ${_wasm_include})
foreach(entry glm:glm eigen3/Eigen:Eigen nlohmann:nlohmann tiny_gltf.h:tiny_gltf.h)
  string(REPLACE ":" ";" pair ${entry})
  list(GET pair 0 from)
  list(GET pair 1 to)
  if(NOT EXISTS /usr/include/${from})
    message(FATAL_ERROR "web/wasm needs /usr/include/${from} (scripts/install_deps.sh installs it)")
  endif()
  file(CREATE_LINK /usr/include/${from} ${_wasm_include}/${to} SYMBOLIC)
endforeach()
foreach(target glm::glm Eigen3::Eigen nlohmann_json::nlohmann_json)
  add_library(${target} INTERFACE IMPORTED)
  target_include_directories(${target} SYSTEM INTERFACE ${_wasm_include})
endforeach()
