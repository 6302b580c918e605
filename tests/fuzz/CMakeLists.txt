# libFuzzer targets for the input readers (docs/reliability.md#fuzzing); built only with
# -DCIMPC_BUILD_FUZZERS=ON and Clang (scripts/fuzz.sh configures both). Each target is
# fuzz_target.cpp with its own CIMPC_FUZZ_TARGET, under AddressSanitizer and UBSan.
set(cimpc_fuzz_targets urdf yaml walker trajopt environment biped)
set(index 0)
foreach(name IN LISTS cimpc_fuzz_targets)
  math(EXPR index "${index} + 1")
  set(target cimpc_fuzz_${name})
  add_executable(${target} fuzz_target.cpp)
  target_link_libraries(${target} PRIVATE cimpc::io)
  target_compile_definitions(${target} PRIVATE CIMPC_FUZZ_TARGET=${index}
    CIMPC_FUZZ_TRAJOPT_DIR="${PROJECT_SOURCE_DIR}/examples/trajopt"
    CIMPC_FUZZ_ACHILLES_URDF="${PROJECT_SOURCE_DIR}/examples/achilles/achilles.urdf")
  set(flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            -fno-omit-frame-pointer -g -O1)
  target_compile_options(${target} PRIVATE ${flags} -Wall -Wextra)
  target_link_options(${target} PRIVATE ${flags})
endforeach()
