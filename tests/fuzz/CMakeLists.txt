# libFuzzer harnesses (`make fuzz`, or CXX=clang++ cmake -DCLEAVE_FUZZ=ON; then tests/fuzz/run.sh BUILD SECONDS).
# The engine objects are instrumented for coverage and built with AddressSanitizer + UBSan, so in this
# build tree build/cleave is a sanitizer build too. The same harnesses are built as plain programs
# replaying the committed corpus in every normal build (tests/CMakeLists.txt, label `fuzz`).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CLEAVE_FUZZ needs clang (libFuzzer comes with it): CXX=clang++ cmake -DCLEAVE_FUZZ=ON ...")
endif()

set(CLEAVE_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(cleave_objects PRIVATE -fsanitize=fuzzer-no-link ${CLEAVE_FUZZ_SAN})
target_link_options(cleave PRIVATE -fsanitize=fuzzer-no-link ${CLEAVE_FUZZ_SAN})

foreach(h deck expression params)
  add_executable(fuzz_${h} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.cpp)
  target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${CLEAVE_FUZZ_SAN} ${CLEAVE_WARNINGS})
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer ${CLEAVE_FUZZ_SAN})
  target_link_libraries(fuzz_${h} PRIVATE cleave_objects)
  set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
