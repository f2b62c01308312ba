if(TARGET wavanim::ik)
  add_subdirectory(drag)
endif()
add_subdirectory(crowd)
