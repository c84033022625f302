#include "core/json_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"

namespace maglev {
namespace {

TEST(JsonIo, MatrixRoundTripIsExact) {
  // Shortest round-trip printing (nlohmann's dtoa) must read back bit for bit.
  Matrix m(2, 3);
  m << 0.1, 1.0 / 3.0, -2.5e-300, 1e300, std::nextafter(1.0, 2.0), -0.0;
  const Json j = parse_json(dump_json(matrix_to_json(m)), "test");
  const Matrix back = matrix_from_json(j, "test");
  ASSERT_EQ(back.rows(), 2);
  ASSERT_EQ(back.cols(), 3);
  for (Eigen::Index i = 0; i < m.size(); ++i) EXPECT_EQ(back.data()[i], m.data()[i]);
}

TEST(JsonIo, EmptyMatrixTakesTheHintedShape) {
  const Matrix m = matrix_from_json(Json::array(), "B", 0, 3);
  EXPECT_EQ(m.rows(), 0);
  EXPECT_EQ(m.cols(), 3);
}

TEST(JsonIo, RaggedRowIsNamed) {
  try {
    matrix_from_json(parse_json("[[1,2],[3]]", "t"), "sys.json: A");
    FAIL() << "accepted a ragged matrix";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("sys.json: A: row 1 has 1 entries"), std::string::npos)
        << e.what();
  }
}

TEST(JsonIo, NonNumberEntryIsNamedWithRowAndColumn) {
  try {
    matrix_from_json(parse_json("[[1,2],[3,\"x\"]]", "t"), "A");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("A[1][1]"), std::string::npos) << e.what();
  }
}

TEST(JsonIo, SyntaxErrorNamesTheSource) {
  try {
    parse_json("{\"A\": [1, 2", "plant.json");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind("plant.json: invalid JSON", 0), 0u) << e.what();
  }
}

TEST(JsonIo, AbsurdNestingIsRefusedNotRecursed) {
  // 100000 levels would overflow a recursive parser's stack; the limit refuses it.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_THROW(parse_json(deep, "deep.json"), InvalidInput);
}

TEST(JsonIo, SizeLimitIsEnforced) {
  JsonLimits small;
  small.max_bytes = 10;
  EXPECT_THROW(parse_json("[1,2,3,4,5,6,7]", "t", small), InvalidInput);
}

TEST(JsonIo, NonFiniteNumbersAreWrittenAsValidJson) {
  EXPECT_EQ(number_to_json(std::numeric_limits<double>::infinity()).get<double>(), 1e308);
  EXPECT_EQ(number_to_json(-std::numeric_limits<double>::infinity()).get<double>(), -1e308);
  EXPECT_TRUE(number_to_json(std::nan("")).is_null());
}

TEST(JsonIo, MissingFileIsNamed) {
  try {
    read_json_file("/nonexistent/dir/sys.json");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/sys.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace maglev
