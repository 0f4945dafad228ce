// Every bundled data set loads with the dimensions, types and ranges its PROVENANCE.md states;
// names with parameters, unknown names and the cache behave as datasets/registry.h says.
#include "core/error.h"
#include "datasets/readers.h"
#include "datasets/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <thread>

namespace fcv {
namespace {

using ::testing::HasSubstr;

std::array<int, 3> dims(int x, int y, int z) { return {x, y, z}; }

double min_of(const Column& c) {
  double lo = INFINITY;
  for (double v : c.values)
    if (!std::isnan(v)) lo = std::min(lo, v);
  return lo;
}
double max_of(const Column& c) {
  double hi = -INFINITY;
  for (double v : c.values)
    if (!std::isnan(v)) hi = std::max(hi, v);
  return hi;
}

TEST(Registry, EveryEntryHasAKindAndBundledFilesExist) {
  for (const auto& e : dataset_entries()) {
    EXPECT_FALSE(e.kind.empty()) << e.name;
    if (e.format != "procedural") {
      EXPECT_TRUE(std::filesystem::exists(datasets_dir() / e.file)) << e.name;
    }
  }
  for (const char* name : {"neghip", "bluntfin", "tooth", "headsq", "headmr", "mri-t1", "mri-t1-labels", "mri-t1-nifti", "frog-labels",
                           "disk-out-ref", "disk-out-ref-tet", "disk-out-ref-hex", "office", "tetramesh", "cars", "flights-200k"})
    EXPECT_NE(find_dataset_entry(name), nullptr) << name;
}

TEST(BundledVolumes, NeghipToothHeadsqHeadmr) {
  const Dataset neghip = load_dataset("neghip");
  EXPECT_EQ(neghip.format, "nrrd");
  EXPECT_STREQ(neghip.kind(), "volume");
  EXPECT_EQ(neghip.volume()->grid.dims, dims(64, 64, 64));
  EXPECT_EQ(neghip.volume()->source_type, ValueType::UInt8);
  EXPECT_EQ(neghip.volume()->range, (std::array<double, 2>{0, 255}));
  EXPECT_EQ(neghip.volume()->name, "neghip");

  const Volume tooth = *load_dataset("tooth").volume();
  EXPECT_EQ(tooth.grid.dims, dims(103, 94, 161));
  EXPECT_EQ(tooth.range, (std::array<double, 2>{0, 255}));

  const Volume headsq = *load_dataset("headsq").volume();
  EXPECT_EQ(headsq.grid.dims, dims(64, 64, 93));
  EXPECT_EQ(headsq.source_type, ValueType::Int16);
  EXPECT_EQ(headsq.grid.spacing, Eigen::Vector3d(3.2, 3.2, 1.5));
  EXPECT_EQ(headsq.range, (std::array<double, 2>{0, 3926}));

  const Dataset headmr = load_dataset("headmr");
  EXPECT_EQ(headmr.format, "metaimage");
  EXPECT_EQ(headmr.volume()->grid.dims, dims(48, 62, 42));
  EXPECT_EQ(headmr.volume()->grid.spacing, Eigen::Vector3d(4, 4, 4));
  EXPECT_EQ(headmr.volume()->source_type, ValueType::UInt8);
}

TEST(BundledVolumes, MriT1LabelsAndNifti) {
  const Volume t1 = *load_dataset("mri-t1").volume();
  EXPECT_EQ(t1.grid.dims, dims(128, 128, 62));
  EXPECT_EQ(t1.grid.spacing, Eigen::Vector3d(2, 2, 3));
  EXPECT_EQ(t1.source_type, ValueType::Int16);
  EXPECT_EQ(t1.range, (std::array<double, 2>{0, 255}));

  const Dataset labels = load_dataset("mri-t1-labels");
  EXPECT_STREQ(labels.kind(), "labels");
  ASSERT_TRUE(labels.label_volume());
  EXPECT_TRUE(labels.label_volume()->grid.same_shape(t1.grid));
  const std::vector<std::pair<std::uint16_t, std::size_t>> expected = {{0, 126},     {1, 729202}, {2, 114711}, {3, 43423},
                                                                        {4, 24061},   {5, 57084},  {6, 47201}};
  EXPECT_EQ(labels.label_volume()->histogram(), expected);

  // The raw block was cut from the NIfTI original: same grid, same values.
  const Dataset nifti = load_dataset("mri-t1-nifti");
  EXPECT_EQ(nifti.format, "nifti");
  EXPECT_EQ(nifti.volume()->grid.dims, t1.grid.dims);
  EXPECT_EQ(nifti.volume()->grid.spacing, t1.grid.spacing);
  EXPECT_EQ(nifti.volume()->source_type, ValueType::Int16);
  EXPECT_EQ(nifti.volume()->values, t1.values);
}

TEST(BundledVolumes, FrogLabels) {
  const Dataset frog = load_dataset("frog-labels");
  const LabelVolume& l = *frog.label_volume();
  EXPECT_EQ(l.grid.dims, dims(500, 470, 136));
  EXPECT_EQ(l.grid.spacing, Eigen::Vector3d(1, 1, 1.5));
  std::map<std::uint16_t, std::size_t> counts;
  for (const auto& [label, n] : l.histogram()) counts[label] = n;
  for (std::uint16_t t = 1; t <= 15; ++t) {
    EXPECT_GE(counts[t], 3891u) << "tissue " << t;
    EXPECT_LE(counts[t], 440722u) << "tissue " << t;
  }
  EXPECT_EQ(counts[14], 3891u);   // spleen, the smallest
  EXPECT_EQ(counts[13], 440722u);  // skeleton, the largest
  std::size_t stray = 0;
  for (const auto& [label, n] : counts)
    if (label > 15) stray += n;
  EXPECT_EQ(stray, 777u);
}

TEST(BundledMeshes, Bluntfin) {
  const Dataset d = load_dataset("bluntfin");
  EXPECT_STREQ(d.kind(), "curvilinear");
  const Mesh& m = *d.mesh();
  EXPECT_EQ(m.structured_dims, dims(40, 32, 32));
  EXPECT_EQ(m.points.size(), 40960u);
  const auto b = m.bounds();
  EXPECT_NEAR(b[0].x(), -7.816, 1e-3);
  EXPECT_NEAR(b[1].x(), 14.362, 1e-3);
  EXPECT_NEAR(b[1].y(), 8.328, 1e-3);
  EXPECT_NEAR(b[1].z(), 5.724, 1e-3);
  ASSERT_NE(m.find_point_attribute("density"), nullptr);
  ASSERT_NE(m.find_point_attribute("momentum"), nullptr);
  ASSERT_NE(m.find_point_attribute("energy"), nullptr);
  EXPECT_EQ(m.find_point_attribute("momentum")->components, 3);
  EXPECT_NEAR(m.find_point_attribute("density")->range()[0], 0.1926, 1e-4);
  EXPECT_NEAR(m.find_point_attribute("density")->range()[1], 4.9775, 1e-4);
  EXPECT_NEAR(m.find_point_attribute("momentum")->range(0)[0], -2.1835, 1e-4);
  EXPECT_NEAR(m.find_point_attribute("momentum")->range(2)[1], 1.5029, 1e-4);
  EXPECT_NEAR(m.find_point_attribute("energy")->range()[1], 25.161, 1e-3);
}

TEST(BundledMeshes, DiskOutRefInAllThreeFiles) {
  for (const char* name : {"disk-out-ref", "disk-out-ref-hex", "disk-out-ref-tet"}) {
    SCOPED_TRACE(name);
    const Dataset d = load_dataset(name);
    const Mesh& m = *d.mesh();
    EXPECT_EQ(m.points.size(), 8499u);
    const bool tet = std::string(name) == "disk-out-ref-tet";
    EXPECT_EQ(m.cell_count(), tet ? 44832u : 7472u);
    EXPECT_EQ(m.cell_types.front(), tet ? CellType::Tetra : CellType::Hexahedron);
    for (const char* attribute : {"Temp", "V", "Pres", "AsH3", "GaMe3", "CH4", "H2"}) EXPECT_NE(m.find_point_attribute(attribute), nullptr) << attribute;
    const Attribute* temp = m.find_point_attribute("Temp");
    ASSERT_NE(temp, nullptr);
    EXPECT_NEAR(temp->range()[0], 293.15, 1e-2);
    EXPECT_NEAR(temp->range()[1], 913.15, 1e-2);
    EXPECT_EQ(m.find_point_attribute("V")->components, 3);
    EXPECT_NEAR(m.find_point_attribute("V")->range(-1)[1], 22.42, 1e-2);
    EXPECT_NEAR(m.find_point_attribute("Pres")->range()[1], 0.02882, 1e-5);
    const auto b = m.bounds();
    EXPECT_NEAR(b[0].z(), -10.0, 1e-3);
    EXPECT_NEAR(b[1].z(), 10.16, 1e-2);
  }
}

TEST(BundledMeshes, OfficeAndTetramesh) {
  const Mesh office = *load_dataset("office").mesh();
  EXPECT_EQ(office.structured_dims, dims(21, 20, 20));
  EXPECT_EQ(office.cell_count(), 7220u);
  ASSERT_NE(office.find_point_attribute("scalars"), nullptr);
  EXPECT_NEAR(office.find_point_attribute("scalars")->range()[0], -3.8696, 1e-4);
  EXPECT_NEAR(office.find_point_attribute("scalars")->range()[1], 0.7186, 1e-4);
  ASSERT_NE(office.find_point_attribute("vectors"), nullptr);
  EXPECT_NEAR(office.find_point_attribute("vectors")->range(-1)[1], 0.805, 1e-3);
  EXPECT_NEAR(office.bounds()[1].x(), 4.5, 1e-4);

  const Mesh tetra = *load_dataset("tetramesh").mesh();
  EXPECT_EQ(tetra.points.size(), 55u);
  EXPECT_EQ(tetra.cell_count(), 160u);
  ASSERT_NE(tetra.find_point_attribute("scalars"), nullptr);
  EXPECT_EQ(tetra.find_point_attribute("scalars")->range(), (std::array<double, 2>{0, 4}));
}

TEST(BundledTables, CarsAndFlights) {
  const Table cars = *load_dataset("cars").table();
  EXPECT_EQ(cars.rows(), 406u);
  ASSERT_EQ(cars.columns.size(), 9u);
  EXPECT_FALSE(cars.find("Name")->numeric);
  EXPECT_FALSE(cars.find("Origin")->numeric);
  EXPECT_TRUE(cars.find("Horsepower")->numeric);
  std::size_t missing_mpg = 0, missing_hp = 0;
  for (double v : cars.find("Miles_per_Gallon")->values) missing_mpg += std::isnan(v);
  for (double v : cars.find("Horsepower")->values) missing_hp += std::isnan(v);
  EXPECT_EQ(missing_mpg, 8u);
  EXPECT_EQ(missing_hp, 6u);
  EXPECT_EQ(min_of(*cars.find("Year")), 1970);
  EXPECT_EQ(max_of(*cars.find("Year")), 1982);

  const Table flights = *load_dataset("flights-200k").table();
  EXPECT_EQ(flights.rows(), 200000u);
  EXPECT_EQ(min_of(*flights.find("delay")), -86);
  EXPECT_EQ(max_of(*flights.find("delay")), 1444);
  EXPECT_EQ(min_of(*flights.find("distance")), 30);
  EXPECT_EQ(max_of(*flights.find("distance")), 4962);
  EXPECT_EQ(min_of(*flights.find("time")), 0);
  EXPECT_NEAR(max_of(*flights.find("time")), 23.9833, 1e-4);
}

TEST(Registry, UnknownNameListsCloseMatches) {
  try {
    load_dataset("neghp");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("neghp"));
    EXPECT_THAT(e.what(), HasSubstr("neghip"));
  }
  try {
    load_dataset("mri-t1-label");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mri-t1-labels"));
  }
}

TEST(Registry, ParametersOnlyForProceduralData) {
  EXPECT_THROW(load_dataset("neghip:size=3"), InputError);
  for (const auto& e : dataset_entries()) {
    if (e.format != "procedural") continue;
    const Dataset d = load_dataset(e.name);
    EXPECT_STREQ(d.kind(), e.kind.c_str()) << e.name;
  }
}

TEST(Registry, PathsAreRead) {
  const auto path = datasets_dir() / "headmr_vtk" / "HeadMRVolume.mhd";
  const Dataset d = load_dataset(path.string());
  EXPECT_EQ(d.format, "metaimage");
  EXPECT_EQ(d.volume()->grid.dims, dims(48, 62, 42));
  EXPECT_THROW(load_dataset("/no/such/file.nhdr"), InputError);
  EXPECT_THROW(read_data_file(datasets_dir() / "neghip" / "PROVENANCE.md"), InputError);
}

TEST(Registry, CacheReturnsOneCopyAcrossThreads) {
  std::vector<std::shared_ptr<const Dataset>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { got[std::size_t(t)] = load_dataset_cached(DatasetRef{"headmr", {}}); });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g.get(), got[0].get());
  const auto path = datasets_dir() / "headmr_vtk" / "HeadMRVolume.mhd";
  EXPECT_NE(load_dataset_cached(DatasetRef{"", path}).get(), got[0].get());  // a file is another entry
  EXPECT_EQ(load_dataset_cached(DatasetRef{"", path}).get(), load_dataset_cached(DatasetRef{"", path}).get());
  EXPECT_THROW(load_dataset_cached(DatasetRef{"neghp", {}}), InputError);
}

}  // namespace
}  // namespace fcv
