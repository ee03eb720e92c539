add_library(onion_warnings INTERFACE)
target_compile_options(onion_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
  $<$<BOOL:${ONION_WERROR}>:-Werror>)

add_library(onion_sanitizers INTERFACE)
if(ONION_SANITIZE)
  target_compile_options(onion_sanitizers INTERFACE
    -fsanitize=${ONION_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(onion_sanitizers INTERFACE -fsanitize=${ONION_SANITIZE})
endif()
