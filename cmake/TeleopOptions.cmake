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
