# libFuzzer targets, built when NCSMAC_FUZZ is on (scripts/fuzz-decode). clang only.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "NCSMAC_FUZZ=ON needs clang (CC=clang CXX=clang++), "
                      "not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(ncsmac_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)

# The wire format's sources are compiled into the fuzzer, instrumented, instead of linking
# ncsmac_mac: building this target builds nothing else.
add_executable(decode_fuzzer
  decode_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/crc16.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/frame.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/wire_format.cpp
)
target_include_directories(decode_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_include_directories(decode_fuzzer SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(decode_fuzzer PRIVATE fmt::fmt)
target_compile_options(decode_fuzzer PRIVATE ${ncsmac_fuzz_flags})
target_link_options(decode_fuzzer PRIVATE ${ncsmac_fuzz_flags})
ncsmac_warnings(decode_fuzzer)

# The testbed's two datagram decoders (docs/app-protocol.md), their sources compiled in the
# same way; byte_order.hpp is a private header beside them.
add_executable(app_protocol_fuzzer
  app_protocol_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/testbed/app_protocol.cpp
)
add_executable(air_envelope_fuzzer
  air_envelope_fuzzer.cpp
  ${PROJECT_SOURCE_DIR}/src/testbed/air_envelope.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/crc16.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/frame.cpp
  ${PROJECT_SOURCE_DIR}/src/mac/wire_format.cpp
)
foreach(fuzzer app_protocol_fuzzer air_envelope_fuzzer)
  target_include_directories(${fuzzer} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_include_directories(${fuzzer} SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
  target_link_libraries(${fuzzer} PRIVATE fmt::fmt)
  target_compile_options(${fuzzer} PRIVATE ${ncsmac_fuzz_flags})
  target_link_options(${fuzzer} PRIVATE ${ncsmac_fuzz_flags})
  ncsmac_warnings(${fuzzer})
endforeach()
