#pragma once
// Whether the sweep may take its eight-column AVX2 loop (sweep_avx2.hpp) on a CPU that has AVX2.
// On by default; tests turn it off to check that both loops draw the same bytes, and
// `voxel bench --scalar` to measure the portable loop alone.
namespace voxel {

void set_sweep_simd(bool allowed);
bool sweep_simd();

}  // namespace voxel
