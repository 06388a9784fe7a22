#include "codec/view/selection.h"

#include <gtest/gtest.h>

namespace vdpm {
namespace {

Hierarchy FourLeaves() {
  Hierarchy h;
  h.tree = Tree{2, 2};
  h.leaf_layers = {std::vector<LayerInfo>(4), std::vector<LayerInfo>(2), std::vector<LayerInfo>(1),
                   std::vector<LayerInfo>(6)};
  return h;
}

TEST(Selection, AllBaseAndLists) {
  Hierarchy h = FourLeaves();
  EXPECT_EQ(ParseSelection("all", h).value(), (std::vector<int>{3, 1, 0, 5}));
  EXPECT_EQ(ParseSelection("base", h).value(), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(ParseSelection("0:full,3:2", h).value(), (std::vector<int>{3, -1, -1, 2}));
}

TEST(Selection, ErrorsNameTheProblem) {
  Hierarchy h = FourLeaves();
  EXPECT_EQ(ParseSelection("4:1", h).status().message(), "--select: no leaf 4 (the file has 4)");
  EXPECT_EQ(ParseSelection("1:2", h).status().message(), "--select: leaf 1 has 1 layers, 2 requested");
  EXPECT_EQ(ParseSelection("1:1,1:0", h).status().message(), "--select: leaf 1 listed twice");
  EXPECT_FALSE(ParseSelection("x", h).ok());
  EXPECT_FALSE(ParseSelection("1:-1", h).ok());
  // --select "": an error, not an empty mesh; so is an empty item.
  EXPECT_EQ(ParseSelection("", h).status().message(), "--select is empty (give all, base or LEAF:LAYERS,...)");
  EXPECT_EQ(ParseSelection("0:1,", h).status().message(), "--select: '' is not LEAF:LAYERS");
  EXPECT_EQ(ParseSelection(",0:1", h).status().message(), "--select: '' is not LEAF:LAYERS");
}

}  // namespace
}  // namespace vdpm
