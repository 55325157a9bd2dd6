// The probes' declarations: a name is declared once (again: the same handle, unless its unit
// differs), a probe reads NaN until set, and reading a name never declared is an error that
// names the declared ones.
#include "pellet/engine/probes.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pellet;

TEST(Probes, ADeclaredProbeIsSetByItsHandleAndReadByItsName)
{
    Probes p;
    const auto dp = p.declare({"fluid/pressure_drop", "Pa", "inlet to outlet"});
    const auto cells = p.declare({"fluid/cells", "-", "active cells"});
    EXPECT_TRUE(std::isnan(p.at("fluid/pressure_drop")));
    p.set(dp, 274.0);
    p.set(cells, 12320.0);
    EXPECT_EQ(p.at("fluid/pressure_drop"), 274.0);
    EXPECT_EQ(p.at("fluid/cells"), 12320.0);
    // Declared again (a plugin set up a second time): the same probe, its value kept.
    p.set(p.declare({"fluid/pressure_drop", "Pa", "inlet to outlet"}), 275.0);
    ASSERT_EQ(p.specs().size(), 2u);
    EXPECT_EQ(p.values()[0], 275.0);
    EXPECT_THROW(p.declare({"fluid/pressure_drop", "bar", ""}), std::logic_error);
    try {
        p.at("fluid/pressure_dorp");
        ADD_FAILURE() << "a misspelt name was read";
    } catch (const std::out_of_range& e) {
        EXPECT_NE(std::string(e.what()).find("fluid/pressure_drop, fluid/cells"), std::string::npos) << e.what();
    }
}
