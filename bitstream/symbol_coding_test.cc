#include "bitstream/symbol_coding.h"

#include <gtest/gtest.h>

#include <random>

namespace vdpm {
namespace {

TEST(SymbolCoding, RoundTripsSkewedAndEmptySequences) {
  std::mt19937 rng(7);
  std::geometric_distribution<uint32_t> geo(0.3);
  std::vector<uint32_t> symbols(5000);
  for (auto& s : symbols) s = geo(rng);
  symbols[17] = 1u << 30;  // one large outlier

  ByteWriter w;
  WriteSymbolStream(symbols, w);
  WriteSymbolStream({}, w);
  ByteReader r(w.bytes());
  EXPECT_EQ(ReadSymbolStream(r, symbols.size()), symbols);
  EXPECT_TRUE(ReadSymbolStream(r, 0).empty());
  EXPECT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.at_end());
  // Skewed data must compress well below 32 bits a symbol.
  EXPECT_LT(w.size() * 8, symbols.size() * 4);
}

TEST(SymbolCoding, RejectsTruncationAndWrongCount) {
  std::vector<uint32_t> symbols(100, 3);
  symbols[50] = 9;
  ByteWriter w;
  WriteSymbolStream(symbols, w);
  std::vector<uint8_t> bytes = w.bytes();

  std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 1);
  ByteReader truncated(cut);
  ReadSymbolStream(truncated, symbols.size());
  EXPECT_FALSE(truncated.ok());

  ByteReader zero(bytes);
  ReadSymbolStream(zero, 0);
  EXPECT_FALSE(zero.ok());
}

TEST(SymbolCoding, ZigZag) {
  for (int32_t v : {0, -1, 1, -2, 2, INT32_MIN, INT32_MAX}) EXPECT_EQ(UnZigZag(ZigZag(v)), v);
  EXPECT_EQ(ZigZag(-1), 1u);
  EXPECT_EQ(ZigZag(1), 2u);
}

}  // namespace
}  // namespace vdpm
