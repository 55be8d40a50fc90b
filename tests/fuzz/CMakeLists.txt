# Fuzz targets (libFuzzer) for the readers of untrusted input: scene files, repose configs, measured data
# sets, STL files and simulation states (checkpoints). In the ordinary build each target replays its committed corpus under CTest; with
# -DBALLAST_FUZZ=ON (clang, scripts/fuzz) the same files build as libFuzzer binaries with AddressSanitizer
# and UndefinedBehaviorSanitizer.
set(BALLAST_FUZZ_TARGETS scene repose_config measured_data stl state)
foreach(target ${BALLAST_FUZZ_TARGETS})
  if(BALLAST_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    add_executable(fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME "fuzz: the ${target} corpus replays without a crash"
             COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  target_link_libraries(fuzz_${target} PRIVATE ballast_scene ballast_loop)
endforeach()
