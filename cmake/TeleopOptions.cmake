# teleop::warnings: the warning set every library, executable and test links.
add_library(teleop_warnings INTERFACE)
add_library(teleop::warnings ALIAS teleop_warnings)
target_compile_options(teleop_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(TELEOP_WERROR)
  target_compile_options(teleop_warnings INTERFACE -Werror)
endif()

# Sanitizers apply to everything built here (Fast DDS itself is Debian's, uninstrumented).
if(TELEOP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The linker: mold when it is installed (deploy/setup.sh installs it): a project of a hundred
# executables spends much of a clean build linking, most of it in the sanitizer builds.
# TELEOP_LINKER=default keeps the toolchain's own linker.
set(TELEOP_LINKER "auto" CACHE STRING "Linker: auto (mold when found), mold, or default")
set_property(CACHE TELEOP_LINKER PROPERTY STRINGS auto mold default)
if(NOT TELEOP_LINKER STREQUAL "default")
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=mold TELEOP_HAVE_MOLD)
  if(TELEOP_HAVE_MOLD)
    add_link_options(-fuse-ld=mold)
  elseif(TELEOP_LINKER STREQUAL "mold")
    message(FATAL_ERROR "TELEOP_LINKER=mold, but ${CMAKE_CXX_COMPILER} cannot link with mold "
                        "(apt-get install mold, or -DTELEOP_LINKER=default)")
  endif()
endif()
