// voxel_test_make_dataset DIR [--utm]: writes the generated "hills" test dataset (300 x 200 cells)
// to DIR, for test drivers that are not C++ (the browser tests). --utm: georeferenced, 30 m cells
// in UTM 33N (EPSG:32633) round 60.1 N 15.3 E, for the web-map tiles.
#include <iostream>
#include <string>

#include "server_test_support.hpp"

int main(int argc, char** argv) {
  const bool utm = argc == 3 && std::string(argv[2]) == "--utm";
  if (argc != 2 && !utm) {
    std::cerr << "usage: voxel_test_make_dataset DIR [--utm]\n";
    return 2;
  }
  try {
    voxel::test::GeneratedDataset spec;
    if (utm) {
      spec.cell_size_m = 30;
      spec.extra = {{"crs", {{"wkt", "EPSG:32633"}, {"epsg", 32633}}},
                    {"geotransform", {512200.0, 30.0, 0.0, 6667000.0, 0.0, -30.0}}};
    }
    voxel::test::write_generated_dataset(argv[1], spec);
  } catch (const std::exception& e) {
    std::cerr << "voxel_test_make_dataset: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
