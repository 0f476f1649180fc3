// Layer visibility: defaults, names, keys.
#include <gtest/gtest.h>

#include <set>

#include "botlab/viewer/layers.hpp"

namespace botlab::viewer {
namespace {

TEST(Layers, TableHasEveryLayerOnceWithDistinctNamesAndKeys) {
  std::set<std::string> names;
  std::set<char> keys;
  for (std::size_t i = 0; i < kNumLayers; ++i) {
    const LayerInfo& info = layer_table()[i];
    EXPECT_EQ(static_cast<std::size_t>(info.layer), i);
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_TRUE(keys.insert(info.key).second) << info.key;
  }
  // Keys the window uses for other things must not toggle layers.
  for (char k : {'h', 'q', ' ', 'r', 'x', 's', '0', '+', '-'}) EXPECT_EQ(keys.count(k), 0u) << k;
}

TEST(Layers, DefaultsAndToggles) {
  LayerVisibility v;
  EXPECT_TRUE(v.shown(Layer::kMap));
  EXPECT_FALSE(v.shown(Layer::kDistances));
  EXPECT_TRUE(v.toggle_key('d'));
  EXPECT_TRUE(v.shown(Layer::kDistances));
  EXPECT_FALSE(v.toggle_key('Z'));
}

TEST(Layers, NamedListsAndAll) {
  LayerVisibility v;
  v.set_named("all", false);
  for (const LayerInfo& info : layer_table()) EXPECT_FALSE(v.shown(info.layer));
  v.set_named("map,particles", true);
  EXPECT_TRUE(v.shown(Layer::kMap));
  EXPECT_TRUE(v.shown(Layer::kParticles));
  EXPECT_FALSE(v.shown(Layer::kLidar));
  try {
    v.set_named("map,lidr", true);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown layer 'lidr'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lidar"), std::string::npos) << e.what();
  }
}

TEST(Layers, ShowAndHideApplyAllFirstThenNames) {
  LayerVisibility only_map;
  only_map.apply("map", "all");
  for (const LayerInfo& info : layer_table())
    EXPECT_EQ(only_map.shown(info.layer), info.layer == Layer::kMap) << info.name;
  LayerVisibility all_but_lidar;
  all_but_lidar.apply("all", "lidar");
  for (const LayerInfo& info : layer_table())
    EXPECT_EQ(all_but_lidar.shown(info.layer), info.layer != Layer::kLidar) << info.name;
  LayerVisibility v;
  EXPECT_THROW(v.apply("map", "map"), std::invalid_argument);
  EXPECT_THROW(v.apply("all", "all"), std::invalid_argument);
  EXPECT_THROW(v.apply("nope", ""), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::viewer
