// The SQLite map store: bit-exact round trips, the R*Tree query against a brute-force scan, ids
// across sessions, refusal of bad landmarks, and of truncated, foreign, wrong-version and corrupt
// files with the file named, and atomic saves that an exception cannot break.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random_landmarks.hpp"
#include "signature_slam/matching/map_file.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace signature_slam {
namespace {

namespace fs = std::filesystem;

class MapStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "map_store_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  MapStore random_map(int n, unsigned seed, std::vector<Landmark>* added = nullptr) {
    Rng rng(seed);
    MapStore map;
    for (int i = 0; i < n; ++i) {
      Landmark lm = test::random_landmark(rng, 10);
      lm.id = map.add(lm);
      if (added != nullptr) added->push_back(lm);
    }
    return map;
  }

  fs::path dir_;
};

std::vector<char> read_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& p, const std::vector<char>& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool bit_equal(const Landmark& a, const Landmark& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), sizeof(float) * static_cast<std::size_t>(x.size())) == 0;
  };
  return a.id == b.id && same(a.mean, b.mean) && same(a.covariance, b.covariance) &&
         same(a.colour_probs, b.colour_probs) &&
         std::memcmp(&a.lambda, &b.lambda, sizeof(float)) == 0 &&
         std::memcmp(&a.weight, &b.weight, sizeof(float)) == 0 && a.first_seen == b.first_seen &&
         a.last_seen == b.last_seen && a.observations == b.observations;
}

// The message of the MapFileError that loading `p` throws ("" if it loads).
std::string load_error(const std::string& p) {
  try {
    MapStore::load(p);
  } catch (const MapFileError& e) {
    return e.what();
  }
  return "";
}

TEST_F(MapStoreTest, ThousandLandmarksRoundTripBitExact) {
  std::vector<Landmark> added;
  const MapStore map = random_map(1000, 1, &added);
  map.save(path("map.db"));
  const MapStore loaded = MapStore::load(path("map.db"));
  ASSERT_EQ(loaded.size(), 1000u);
  EXPECT_EQ(loaded.next_id(), 1001u);
  EXPECT_EQ(loaded.colour_bins(), 10);
  const std::vector<Landmark> back = loaded.all();
  ASSERT_EQ(back.size(), added.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_TRUE(bit_equal(back[i], added[i])) << "landmark " << added[i].id;
  }
  EXPECT_TRUE(bit_equal(loaded.get(500), added[499]));
  EXPECT_EQ(loaded.bounds().min, map.bounds().min);
  EXPECT_EQ(loaded.bounds().max, map.bounds().max);
}

TEST_F(MapStoreTest, BoxQueryEqualsBruteForceOverExtents) {
  // Independent computation: intersect the query cube with every landmark's box (a new
  // landmark's is its extent, mean +- 2 marginal sd, padded by kBoxPadding) by hand. The R*Tree
  // stores float boxes rounded outwards, so only landmarks clearly inside or outside (by 1e-5 m)
  // are compared.
  std::vector<Landmark> added;
  const MapStore map = random_map(2000, 2, &added);
  Rng rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d c(u(rng), u(rng), 1.0 + 0.1 * u(rng));
    const double r = 0.2 + 0.05 * std::abs(u(rng));
    std::vector<std::uint64_t> got;
    for (const Landmark& lm : map.query_box(c, r)) got.push_back(lm.id);
    for (const Landmark& lm : added) {
      const Eigen::Vector3d m = lm.mean.cast<double>();
      const Eigen::Vector3d half =
          MapStore::kExtentSigmas * lm.covariance.diagonal().cast<double>().cwiseSqrt() +
          Eigen::Vector3d::Constant(MapStore::kBoxPadding);
      const Eigen::Vector3d gap = ((m - c).cwiseAbs() - half - Eigen::Vector3d::Constant(r));
      const bool in = std::find(got.begin(), got.end(), lm.id) != got.end();
      if (gap.maxCoeff() < -1e-5) {
        EXPECT_TRUE(in) << "query " << q << " missed " << lm.id;
      } else if (gap.maxCoeff() > 1e-5) {
        EXPECT_FALSE(in) << "query " << q << " returned " << lm.id;
      }
    }
  }
}

TEST_F(MapStoreTest, IdsContinueAfterReloadAndUpdatesPersist) {
  MapStore first = random_map(5, 4);
  Landmark changed = first.get(3);
  changed.observations = 99;
  changed.mean.x() += 1.0f;
  first.update(changed);
  first.save(path("session.db"));
  MapStore second = MapStore::load(path("session.db"));
  EXPECT_EQ(second.get(3).observations, 99u);
  EXPECT_EQ(second.get(3).mean, changed.mean);
  Rng rng(5);
  EXPECT_EQ(second.add(test::random_landmark(rng, 10)), 6u);
  EXPECT_EQ(second.size(), 6u);
}

TEST_F(MapStoreTest, UpdatesKeepTheIndexAndTheFileCurrent) {
  // A landmark dragged 1 m in 1 cm steps (each step inside the box padding, some not): after
  // every step the spatial query at its new mean finds it; at the end the query at its old
  // place does not; after a save and load every landmark equals the live one bit for bit.
  std::vector<Landmark> added;
  MapStore map = random_map(300, 12, &added);
  Landmark lm = map.get(1);
  const Eigen::Vector3d start = lm.mean.cast<double>();
  for (int step = 1; step <= 100; ++step) {
    lm.mean.x() += 0.01f;
    lm.observations += 1;
    map.update(lm);
    bool found = false;
    for (const Landmark& near : map.query_box(lm.mean.cast<double>(), 0.001)) {
      found = found || near.id == 1;
    }
    ASSERT_TRUE(found) << "step " << step;
  }
  for (const Landmark& near : map.query_box(start, 0.001)) EXPECT_NE(near.id, 1u);
  Landmark small = map.get(2);
  small.observations = 7;  // no move: only the stored signature changes
  map.update(small);
  map.save(path("map.db"));
  const MapStore loaded = MapStore::load(path("map.db"));
  const std::vector<Landmark> live = map.all(), back = loaded.all();
  ASSERT_EQ(live.size(), back.size());
  for (std::size_t i = 0; i < live.size(); ++i) EXPECT_TRUE(bit_equal(live[i], back[i])) << i;
  EXPECT_EQ(loaded.get(2).observations, 7u);
}

TEST_F(MapStoreTest, EmptyMapRoundTrips) {
  MapStore().save(path("empty.db"));
  const MapStore loaded = MapStore::load(path("empty.db"));
  EXPECT_EQ(loaded.size(), 0u);
  EXPECT_EQ(loaded.next_id(), 1u);
  EXPECT_EQ(loaded.colour_bins(), -1);
}

TEST_F(MapStoreTest, BadLandmarksAreRefused) {
  MapStore map;
  Rng rng(6);
  const Landmark good = test::random_landmark(rng, 10);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Landmark> bad(8, good);
  bad[0].mean.x() = nan;
  bad[1].covariance(0, 0) = -1.0f;  // not PSD
  bad[2].covariance(0, 1) += 0.5f;  // not symmetric
  bad[3].colour_probs[0] += 0.5f;   // sums to 1.5
  bad[4].lambda = 0.0f;
  bad[5].last_seen = bad[5].first_seen - 1;
  bad[6].weight = std::numeric_limits<float>::infinity();
  bad[7].colour_probs[0] += bad[7].colour_probs[1];  // a zero bin (infinite categorical KL)
  bad[7].colour_probs[1] = 0.0f;
  for (const Landmark& lm : bad) EXPECT_THROW(map.add(lm), std::invalid_argument);
  EXPECT_EQ(map.size(), 0u);
  EXPECT_EQ(map.add(good), 1u);
  Landmark other_bins = good;
  other_bins.colour_probs = Eigen::VectorXf::Constant(4, 0.25f);
  EXPECT_THROW(map.add(other_bins), std::invalid_argument);
  Landmark unknown = good;
  unknown.id = 42;
  EXPECT_THROW(map.update(unknown), std::out_of_range);
  EXPECT_THROW(map.get(42), std::out_of_range);
  EXPECT_THROW(map.query_box(Eigen::Vector3d::Zero(), -1.0), std::invalid_argument);
  EXPECT_EQ(map.size(), 1u);
}

TEST_F(MapStoreTest, TruncatedFileIsRefused) {
  random_map(300, 7).save(path("map.db"));
  const std::vector<char> bytes = read_bytes(path("map.db"));
  for (const std::size_t keep : {bytes.size() / 2, bytes.size() - 100, std::size_t{50}}) {
    write_bytes(path("cut.db"), std::vector<char>(bytes.begin(), bytes.begin() + keep));
    const std::string error = load_error(path("cut.db"));
    EXPECT_NE(error.find(path("cut.db")), std::string::npos) << error;
    EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                error.find("not an SQLite database") != std::string::npos)
        << error;
    EXPECT_EQ(read_bytes(path("cut.db")).size(), keep) << "load must not write";
  }
  write_bytes(path("zero.db"), {});
  EXPECT_NE(load_error(path("zero.db")).find("empty file"), std::string::npos);
  EXPECT_NE(load_error(path("missing.db")).find("cannot be opened"), std::string::npos);
}

TEST_F(MapStoreTest, WrongSchemaVersionAndForeignFilesAreRefused) {
  random_map(10, 8).save(path("map.db"));
  const std::vector<char> bytes = read_bytes(path("map.db"));
  // The SQLite header keeps user_version (our schema version) big-endian at offset 60 and
  // application_id at offset 68.
  std::vector<char> version = bytes;
  version[63] = 7;
  write_bytes(path("v7.db"), version);
  EXPECT_NE(load_error(path("v7.db")).find("schema version 7, this build reads version 1"),
            std::string::npos)
      << load_error(path("v7.db"));
  std::vector<char> foreign = bytes;
  std::fill(foreign.begin() + 68, foreign.begin() + 72, 0);
  write_bytes(path("foreign.db"), foreign);
  EXPECT_NE(load_error(path("foreign.db")).find("not a signature_slam map"), std::string::npos);
  std::ofstream(path("text.db")) << "id,x,y,z\n1,2,3,4\n" << std::string(4096, 'x');
  const std::string text_error = load_error(path("text.db"));
  EXPECT_NE(text_error.find("map file '" + path("text.db") + "': not an SQLite database"),
            std::string::npos)
      << text_error;
}

TEST_F(MapStoreTest, CorruptRowIsRefusedNamingTheLandmark) {
  // Overwrite the stored mean x of landmark 1 (found by its bytes) with a NaN: SQLite's
  // integrity check cannot see it, the row check must.
  std::vector<Landmark> added;
  random_map(20, 9, &added).save(path("map.db"));
  std::vector<char> bytes = read_bytes(path("map.db"));
  const float x = added[0].mean.x();
  char pattern[sizeof(float)];
  std::memcpy(pattern, &x, sizeof x);
  auto at = std::search(bytes.begin(), bytes.end(), pattern, pattern + sizeof pattern);
  ASSERT_NE(at, bytes.end());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&*at, &nan, sizeof nan);
  write_bytes(path("nan.db"), bytes);
  EXPECT_NE(load_error(path("nan.db")).find("landmark 1: mean is not finite"), std::string::npos)
      << load_error(path("nan.db"));
}

TEST_F(MapStoreTest, CorruptIndexIsRefused) {
  // An R*Tree leaf entry is the rowid (8 bytes) then min_x, max_x, ... as float32, all
  // big-endian; min_x of a new landmark is mean_x - 2 sd_x - kBoxPadding rounded down to a
  // float. Overwrite landmark 1's min_x with 1000 m: its box no longer contains its mean (nor
  // fits in its parent node), which the R*Tree check or the row check must report.
  std::vector<Landmark> added;
  random_map(50, 13, &added).save(path("map.db"));
  const Landmark& lm = added[0];
  const double min_x = lm.mean.x() - MapStore::kExtentSigmas * std::sqrt(lm.covariance(0, 0)) -
                       MapStore::kBoxPadding;
  float f = static_cast<float>(min_x);
  if (f > min_x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  const auto big_endian = [](float v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    std::vector<char> b(4);
    for (int i = 0; i < 4; ++i) b[i] = static_cast<char>((u >> (24 - 8 * i)) & 0xff);
    return b;
  };
  std::vector<char> pattern = {0, 0, 0, 0, 0, 0, 0, 1};
  const std::vector<char> coordinate = big_endian(f);
  pattern.insert(pattern.end(), coordinate.begin(), coordinate.end());
  std::vector<char> bytes = read_bytes(path("map.db"));
  const auto at = std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end());
  ASSERT_NE(at, bytes.end());
  const std::vector<char> far = big_endian(1000.0f);
  std::copy(far.begin(), far.end(), at + 8);
  write_bytes(path("index.db"), bytes);
  const std::string error = load_error(path("index.db"));
  EXPECT_NE(error.find("map file '" + path("index.db") + "'"), std::string::npos) << error;
  EXPECT_NE(error.find("R*Tree"), std::string::npos) << error;
}

TEST_F(MapStoreTest, InterruptedSaveLeavesThePreviousFileLoadable) {
  std::vector<Landmark> old_landmarks;
  random_map(200, 10, &old_landmarks).save(path("map.db"));
  const std::vector<char> before = read_bytes(path("map.db"));
  const MapStore bigger = random_map(1000, 11);
  int calls = 0;
  EXPECT_THROW(bigger.save(path("map.db"),
                           [&](double) {
                             if (++calls == 3) throw std::runtime_error("power cut");
                           }),
               std::runtime_error);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(read_bytes(path("map.db")), before);
  const MapStore loaded = MapStore::load(path("map.db"));
  ASSERT_EQ(loaded.size(), 200u);
  EXPECT_TRUE(bit_equal(loaded.get(200), old_landmarks.back()));
  // The temporary file is cleaned up: only map.db is left in the directory.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  // A save into a missing directory fails with the file named and writes nothing.
  EXPECT_THROW(bigger.save(path("no/such/dir/map.db")), MapFileError);
  // The completed save replaces the file.
  double last = 0.0;
  bigger.save(path("map.db"), [&](double f) { last = f; });
  EXPECT_EQ(last, 1.0);
  EXPECT_EQ(MapStore::load(path("map.db")).size(), 1000u);
}

TEST_F(MapStoreTest, SaveThroughASymbolicLinkKeepsTheLinkAndWritesItsTarget) {
  fs::create_directory(dir_ / "maps");
  random_map(5, 12).save(path("maps/room.db"));
  fs::create_symlink("maps/room.db", dir_ / "current.db");
  random_map(7, 13).save(path("current.db"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "current.db"));
  EXPECT_EQ(fs::read_symlink(dir_ / "current.db"), fs::path("maps/room.db"));
  EXPECT_EQ(MapStore::load(path("maps/room.db")).size(), 7u);
  // A link to a file that does not exist yet creates that file.
  fs::create_symlink("maps/new.db", dir_ / "next.db");
  random_map(3, 14).save(path("next.db"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "next.db"));
  EXPECT_EQ(MapStore::load(path("maps/new.db")).size(), 3u);
  // Only the maps are left: no temporary beside the link or the target.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "maps"), fs::directory_iterator()), 2);
}

TEST_F(MapStoreTest, SaveKeepsThePermissionsOfTheFileItReplaces) {
  random_map(5, 15).save(path("map.db"));
  ASSERT_EQ(::chmod(path("map.db").c_str(), 0600), 0);
  random_map(6, 16).save(path("map.db"));
  struct stat st {};
  ASSERT_EQ(::stat(path("map.db").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  ASSERT_EQ(::chmod(path("map.db").c_str(), 0640), 0);
  random_map(7, 17).save(path("map.db"));
  ASSERT_EQ(::stat(path("map.db").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

// The pid of a process that has exited (and been reaped).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST_F(MapStoreTest, TemporariesOfAKilledSaveAreRemovedThoseOfLiveProcessesKept) {
  random_map(5, 18).save(path("map.db"));
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getpid());
  const std::vector<std::string> names = {
      "map.db.tmp." + dead + ".0", "map.db.tmp." + dead + ".0-journal",
      "map.db.tmp." + alive + ".3", "other.db.tmp." + dead + ".0", "map.db.tmp.notapid"};
  for (const std::string& name : names) write_bytes(path(name), {'x'});
  const std::vector<std::string> removed = remove_stale_map_temporaries(path("map.db"));
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(path("map.db.tmp." + dead + ".0")));
  EXPECT_FALSE(fs::exists(path("map.db.tmp." + dead + ".0-journal")));
  EXPECT_TRUE(fs::exists(path("map.db.tmp." + alive + ".3")));
  EXPECT_TRUE(fs::exists(path("other.db.tmp." + dead + ".0")));
  EXPECT_TRUE(fs::exists(path("map.db.tmp.notapid")));
  EXPECT_EQ(MapStore::load(path("map.db")).size(), 5u);
  // Through a link, the temporaries beside its target are the ones looked at.
  fs::create_symlink("map.db", dir_ / "link.db");
  write_bytes(path("map.db.tmp." + dead + ".1"), {'x'});
  EXPECT_EQ(remove_stale_map_temporaries(path("link.db")).size(), 1u);
}

}  // namespace
}  // namespace signature_slam
