#include "io/overrides.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace wedgeshift {
namespace {

TEST(Overrides, ParsesPathAndValueAtFirstEquals) {
  const Override o = Overrides::ParseOne("actuator.alpha_deg=9.5");
  EXPECT_EQ(o.path, "actuator.alpha_deg");
  EXPECT_EQ(o.value, "9.5");
  const Override list = Overrides::ParseOne(" gears[0].locked = [C1234,CB1R] ");
  EXPECT_EQ(list.path, "gears[0].locked");
  EXPECT_EQ(list.value, "[C1234,CB1R]");
  EXPECT_EQ(Overrides::ParseOne("name=a=b").value, "a=b");
  EXPECT_EQ(Overrides::ParseOne("x=").value, "");
}

TEST(Overrides, MissingEqualsOrKeyIsAnError) {
  try {
    Overrides::ParseOne("actuator.alpha_deg");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--set 'actuator.alpha_deg': expected key=value, e.g. --set "
                 "actuator.alpha_deg=9.5");
  }
  EXPECT_THROW(Overrides::ParseOne("=3"), InputError);
}

TEST(Overrides, SetKeepsOrderAndWritesExactNumbers) {
  Overrides o = Overrides::Parse({"a=1", "b.c=x"});
  o.Set("d", 0.1);
  o.Set("e", "[1, 2]");
  ASSERT_EQ(o.items.size(), 4u);
  EXPECT_EQ(o.items[1].path, "b.c");
  EXPECT_EQ(std::stod(o.items[2].value), 0.1);
  EXPECT_EQ(o.items[3].value, "[1, 2]");
  EXPECT_FALSE(o.empty());
  EXPECT_TRUE(Overrides{}.empty());
}

}  // namespace
}  // namespace wedgeshift
