#include <gtest/gtest.h>

#include "core/progress.h"

namespace binsynth {

TEST(Progress, BarLineFitsEveryTerminalWidthAndKeepsTheEta) {
  for (const int columns : {24, 40, 80, 83, 120, 200}) {
    for (const int done : {0, 7, 3000}) {
      const std::string line = progressLine(columns, done, 3000, done / 30, 100, 12345.6, "10:20:30");
      EXPECT_LT(static_cast<int>(line.size()), columns) << columns << ": " << line;
      EXPECT_NE(line.find(std::to_string(done) + "/3000 img"), std::string::npos) << line;
      if (columns >= 40) {
        EXPECT_NE(line.find("ETA 10:20:30"), std::string::npos) << columns << ": " << line;
      }
      if (columns >= 80) {
        EXPECT_NE(line.find("/100 scenes"), std::string::npos) << columns << ": " << line;
      }
    }
  }
  // The bar fills with the images done.
  EXPECT_NE(progressLine(80, 3000, 3000, 100, 100, 1, "0:00:00").find("[#"), std::string::npos);
  EXPECT_EQ(progressLine(80, 0, 3000, 0, 100, 0, "0:00:00").find('#'), std::string::npos);
}

}  // namespace binsynth
