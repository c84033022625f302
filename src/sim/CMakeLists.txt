maglev_layer(sim DEPS core realtime TEST_DEPS lti manipulator test_support)

# The batched loop's kernels (detail/batched_kernels.h), one translation unit per instruction
# set, chosen at run time (batched_closed_loop.h). -ffp-contract=off: no multiply-add is fused,
# so that every lane performs the single-run code's IEEE operations.
set_source_files_properties(batched_kernels_baseline.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-Wno-psabi")
set_source_files_properties(batched_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx2;-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-Wno-psabi")
set_source_files_properties(batched_kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mprefer-vector-width=512;-ffp-contract=off;-fno-math-errno;-fno-trapping-math;-Wno-psabi")
