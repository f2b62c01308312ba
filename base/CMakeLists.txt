# wavanim::base — what every library above the runtime shares and a game may
# link: errors that name the file and place, bounds-checked binary and text
# reading under the input caps, locale-free number text, and outputs
# committed by rename. Standard
# library only; the runtime itself does not use it (it reports by return value).
add_library(wavanim_base src/atomic_file.cpp src/error.cpp src/input_limits.cpp src/number_format.cpp src/text_scanner.cpp)
add_library(wavanim::base ALIAS wavanim_base)
set_target_properties(wavanim_base PROPERTIES EXPORT_NAME base OUTPUT_NAME wavanim_base)
target_include_directories(wavanim_base PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wavanim_base PUBLIC cxx_std_20)
wavanim_warnings(wavanim_base)
wavanim_fuzz_coverage(wavanim_base)

install(TARGETS wavanim_base EXPORT wavanim-base-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
