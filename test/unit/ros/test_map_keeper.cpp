// When the node saves its map (MapKeeper): the autosave period, and after ~reset the earlier
// session's file kept unless the user asked for it to be replaced; in localisation mode the file
// never written.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/random_landmarks.hpp"
#include "ros/map_keeper.hpp"

namespace signature_slam::ros_glue {
namespace {

namespace fs = std::filesystem;
using Clock = MapKeeper::Clock;
using std::chrono::seconds;

class MapKeeperTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "map_keeper_test.XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static MapStore map_of(int n) {
    Rng rng(static_cast<Rng::result_type>(n));
    MapStore map;
    for (int i = 0; i < n; ++i) map.add(test::random_landmark(rng, 10));
    return map;
  }
  static std::size_t landmarks_in(const std::string& p) { return MapStore::load(p).size(); }

  fs::path dir_;
};

TEST_F(MapKeeperTest, AutosavesOncePerPeriodAndNeverWhenOff) {
  const Clock::time_point t0 = Clock::now();
  MapKeeper keeper(path("map.db"), 60.0, false, t0);
  const MapStore map = map_of(4);
  EXPECT_FALSE(keeper.autosave(map, t0 + seconds(59)));
  EXPECT_FALSE(fs::exists(path("map.db")));
  EXPECT_TRUE(keeper.autosave(map, t0 + seconds(60)));
  EXPECT_EQ(landmarks_in(path("map.db")), 4u);
  EXPECT_FALSE(keeper.autosave(map_of(5), t0 + seconds(119)));
  EXPECT_EQ(landmarks_in(path("map.db")), 4u);
  EXPECT_TRUE(keeper.autosave(map_of(5), t0 + seconds(120)));
  EXPECT_EQ(landmarks_in(path("map.db")), 5u);

  MapKeeper off(path("off.db"), 0.0, false, t0);
  EXPECT_FALSE(off.autosave(map, t0 + seconds(100000)));
  EXPECT_FALSE(fs::exists(path("off.db")));
}

TEST_F(MapKeeperTest, LoadsTheMapAndRemovesTemporariesOfAKilledSave) {
  map_of(3).save(path("map.db"));
  // A save killed half-way leaves <file>.tmp.<pid>.<n>; pid 2^22 + 1 is above Linux's pid_max.
  const std::string stale = path("map.db.tmp.4194305.0");
  std::ofstream(stale) << "half a map";
  const MapKeeper keeper(path("map.db"), 60.0, false);
  std::string log;
  EXPECT_EQ(keeper.load(log).size(), 3u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_NE(log.find("removed " + stale), std::string::npos) << log;
  EXPECT_NE(log.find("loaded 3 landmarks"), std::string::npos) << log;
}

TEST_F(MapKeeperTest, AfterResetTheEarlierSessionsFileIsKeptUnlessAsked) {
  map_of(6).save(path("map.db"));
  const Clock::time_point t0 = Clock::now();
  MapKeeper keeper(path("map.db"), 1.0, false, t0);
  keeper.on_reset();
  const MapStore fresh = map_of(2);
  const auto refused = keeper.autosave(fresh, t0 + seconds(2));
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("save_after_reset"), std::string::npos) << *refused;
  EXPECT_FALSE(keeper.autosave(fresh, t0 + seconds(4)));  // said once
  const std::string at_exit = keeper.save_at_exit(&fresh);
  EXPECT_NE(at_exit.find("kept"), std::string::npos) << at_exit;
  EXPECT_EQ(landmarks_in(path("map.db")), 6u);
  // ~save_map is the user asking: it saves, and from then on the file is this session's.
  keeper.save_requested(fresh);
  EXPECT_EQ(landmarks_in(path("map.db")), 2u);
  const MapStore three = map_of(3);
  keeper.save_at_exit(&three);
  EXPECT_EQ(landmarks_in(path("map.db")), 3u);
}

TEST_F(MapKeeperTest, AfterResetSavesWhenAskedByParameterOrWhenThereWasNoFile) {
  map_of(6).save(path("map.db"));
  MapKeeper asked(path("map.db"), 60.0, true);
  asked.on_reset();
  const MapStore two = map_of(2);
  asked.save_at_exit(&two);
  EXPECT_EQ(landmarks_in(path("map.db")), 2u);

  MapKeeper fresh(path("new.db"), 60.0, false);
  fresh.on_reset();
  const MapStore three = map_of(3);
  fresh.save_at_exit(&three);
  EXPECT_EQ(landmarks_in(path("new.db")), 3u);
}

TEST_F(MapKeeperTest, WithoutPathOrFrameNothingIsWritten) {
  MapKeeper none("", 1.0, false);
  EXPECT_FALSE(none.autosave(map_of(1), Clock::now() + seconds(10)));
  EXPECT_NE(none.save_at_exit(nullptr).find("not set"), std::string::npos);
  EXPECT_THROW(none.save_requested(map_of(1)), MapFileError);
  MapKeeper keeper(path("map.db"), 1.0, false);
  EXPECT_NE(keeper.save_at_exit(nullptr).find("no frame"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("map.db")));
}

TEST_F(MapKeeperTest, InLocalisationModeTheFileIsNeverWritten) {
  const std::string file = path("map.db");
  map_of(3).save(file);
  const auto before = fs::last_write_time(file);
  MapKeeper keeper(file, 1.0, false);
  keeper.set_read_only(true);
  const MapStore changed = map_of(5);
  EXPECT_FALSE(keeper.autosave(changed, Clock::now() + seconds(10)));
  EXPECT_THROW(keeper.save_requested(changed), MapFileError);
  EXPECT_NE(keeper.save_at_exit(&changed).find("localisation"), std::string::npos);
  EXPECT_EQ(landmarks_in(file), 3u);
  EXPECT_EQ(fs::last_write_time(file), before);
  // Back in mapping mode the saves write again.
  keeper.set_read_only(false);
  keeper.save_requested(changed);
  EXPECT_EQ(landmarks_in(file), 5u);
}

// ~set_mode_localization during a run: what mapping added so far is saved first (by the exit
// save's rules), then nothing more is written.
TEST_F(MapKeeperTest, EnteringLocalisationModeSavesTheMappedLandmarksFirst) {
  const std::string file = path("map.db");
  map_of(3).save(file);
  MapKeeper keeper(file, 1.0, false);
  const MapStore mapped = map_of(6);
  EXPECT_NE(keeper.enter_read_only(&mapped).find("6 landmarks saved"), std::string::npos);
  EXPECT_EQ(landmarks_in(file), 6u);
  const MapStore later = map_of(8);
  EXPECT_FALSE(keeper.autosave(later, Clock::now() + seconds(10)));
  EXPECT_NE(keeper.save_at_exit(&later).find("localisation"), std::string::npos);
  EXPECT_EQ(landmarks_in(file), 6u);
  EXPECT_NE(keeper.enter_read_only(&later).find("already"), std::string::npos);
  EXPECT_EQ(landmarks_in(file), 6u);

  // After ~reset the earlier session's file is kept, as by the exit save.
  MapKeeper reset(file, 1.0, false);
  reset.on_reset();
  EXPECT_NE(reset.enter_read_only(&later).find("kept as it was"), std::string::npos);
  EXPECT_EQ(landmarks_in(file), 6u);
}

}  // namespace
}  // namespace signature_slam::ros_glue
