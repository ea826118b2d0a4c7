// voxel_test_make_dataset DIR: writes the generated "hills" test dataset (300 x 200 cells) to DIR,
// for test drivers that are not C++ (the browser test).
#include <iostream>

#include "server_test_support.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: voxel_test_make_dataset DIR\n";
    return 2;
  }
  try {
    voxel::test::write_generated_dataset(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "voxel_test_make_dataset: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
