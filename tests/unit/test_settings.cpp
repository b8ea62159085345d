// Settings declared once (io::Settings): the schema's defaults, ranges and allowed values
// come from the declaration and the owner's default member values, and the same
// declaration fills the owner. Enumerations parse and print through one NameTable; the
// geometries come from the registry.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "isph/case/case.hpp"
#include "isph/case/geometry_registry.hpp"
#include "isph/case/scheme_settings_schema.hpp"
#include "isph/core/error.hpp"
#include "isph/core/name_table.hpp"
#include "isph/io/setting.hpp"

namespace {

using namespace isph;

enum class Colour { red, green };

const NameTable<Colour>& colours() {
  static const NameTable<Colour> t{{Colour::red, "red"}, {Colour::green, "green", "the colour of grass"}};
  return t;
}

struct Inner {
  int count = 3;
};

struct Owner {
  Real width = 0.25;
  bool on = true;
  Colour colour = Colour::green;
  Vec2 g{0.0, -9.81};
  Vec3 axis{0.0, 0.0, 1.0};
  std::string label = "box";
  Inner inner;
};

io::Settings<Owner> owner_settings() {
  io::Settings<Owner> k;
  k.add({.key = "box.width", .unit = "m", .range = "(0, 1]", .doc = "width", .note = "; of the box"}, &Owner::width);
  k.add({.key = "box.on", .doc = "switch"}, &Owner::on);
  k.add({.key = "box.colour", .doc = "colour"}, &Owner::colour, colours());
  k.add({.key = "box.g", .unit = "m/s^2", .doc = "gravity"}, &Owner::g);
  k.add({.key = "box.axis", .doc = "axis"}, &Owner::axis);
  k.add({.key = "box.label", .doc = "label"}, &Owner::label);
  k.add({.key = "box.count", .range = ">= 1", .doc = "count"}, io::member(&Owner::inner, &Inner::count));
  return k;
}

TEST(NameTable, ParsesAndNamesEveryValueAndRefusesDuplicates) {
  EXPECT_EQ(colours().parse("green"), Colour::green);
  EXPECT_EQ(colours().name(Colour::red), "red");
  EXPECT_EQ(colours().names(), (std::vector<std::string>{"red", "green"}));
  EXPECT_EQ(colours().entries()[1].doc, "the colour of grass");
  EXPECT_THROW((void)colours().parse("blue"), std::logic_error);
  EXPECT_THROW((NameTable<Colour>{{Colour::red, "red"}, {Colour::green, "red"}}), std::logic_error);
  EXPECT_THROW((NameTable<Colour>{{Colour::red, "red"}, {Colour::red, "green"}}), std::logic_error);
}

TEST(Settings, SchemaTakesItsDefaultsFromTheOwnersMembers) {
  io::Schema schema;
  owner_settings().declare(schema, Owner{});
  const io::ParamSpec* w = schema.find("box.width");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->type, io::ParamType::real);
  EXPECT_EQ(w->default_toml, "0.25");
  EXPECT_EQ(w->doc, "width [m]; of the box");
  EXPECT_EQ(*w->min, 0.0);
  EXPECT_TRUE(w->min_exclusive);
  EXPECT_EQ(*w->max, 1.0);
  EXPECT_FALSE(w->max_exclusive);
  EXPECT_EQ(schema.find("box.on")->default_toml, "true");
  EXPECT_EQ(schema.find("box.colour")->default_toml, "\"green\"");
  EXPECT_EQ(schema.find("box.colour")->allowed, (std::vector<std::string>{"red", "green"}));
  EXPECT_EQ(schema.find("box.g")->default_toml, "[0.0, -9.81]");
  EXPECT_EQ(schema.find("box.g")->vector_size, 2u);
  EXPECT_EQ(schema.find("box.axis")->default_toml, "[0.0, 0.0, 1.0]");
  EXPECT_EQ(schema.find("box.axis")->vector_size, 3u);
  EXPECT_EQ(schema.find("box.label")->default_toml, "\"box\"");
  EXPECT_EQ(schema.find("box.count")->type, io::ParamType::integer);
  EXPECT_EQ(schema.find("box.count")->default_toml, "3");
  EXPECT_EQ(*schema.find("box.count")->min, 1.0);
  EXPECT_FALSE(schema.find("box.count")->max.has_value());

  // Another owner's values are another schema's defaults.
  Owner other;
  other.width = 0.5;
  other.colour = Colour::red;
  io::Schema second;
  owner_settings().declare(second, other);
  EXPECT_EQ(second.find("box.width")->default_toml, "0.5");
  EXPECT_EQ(second.find("box.colour")->default_toml, "\"red\"");
}

TEST(Settings, FillSetsEveryMemberFromTheResolvedCase) {
  io::Schema schema;
  owner_settings().declare(schema, Owner{});
  const auto p = io::read_case_text("[box]\nwidth = 0.75\non = false\ncolour = \"red\"\ng = [1.0, 2.0]\n"
                                    "axis = [1.0, 0.0, 0.0]\nlabel = \"lid\"\ncount = 7\n",
                                    "t.toml", schema);
  Owner o;
  owner_settings().fill(o, p);
  EXPECT_EQ(o.width, 0.75);
  EXPECT_FALSE(o.on);
  EXPECT_EQ(o.colour, Colour::red);
  EXPECT_EQ(o.g, Vec2(1.0, 2.0));
  EXPECT_EQ(o.axis, Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(o.label, "lid");
  EXPECT_EQ(o.inner.count, 7);
  // The range is the reader's: out of it is an InputError naming the key.
  EXPECT_THROW((void)io::read_case_text("[box]\nwidth = 1.5\n", "t.toml", schema), InputError);
}

TEST(Settings, LiftedSettingsFillAPartOfAnOuterOwner) {
  struct Outer {
    int other = 1;
    Owner part;
  };
  const auto lifted = owner_settings().lifted(&Outer::part);
  io::Schema schema;
  Outer defaults;
  defaults.part.width = 0.125;
  lifted.declare(schema, defaults);
  EXPECT_EQ(schema.find("box.width")->default_toml, "0.125");
  Outer o;
  lifted.fill(o, io::read_case_text("[box]\ncount = 2\n", "t.toml", schema));
  EXPECT_EQ(o.part.inner.count, 2);
  EXPECT_EQ(o.part.width, 0.125);  // the schema's default, filled
  EXPECT_EQ(o.other, 1);
}

TEST(Settings, RangesReadAsTheyArePrinted) {
  const auto range = [](const char* text) {
    io::ParamSpec s;
    s.key = "k";
    io::parse_range(text, s);
    return s;
  };
  EXPECT_TRUE(range(">= 0").min == 0.0 && !range(">= 0").min_exclusive && !range(">= 0").max);
  EXPECT_TRUE(range("> 0").min_exclusive);
  EXPECT_TRUE(range("< 2").max == 2.0 && range("< 2").max_exclusive && !range("< 2").min);
  EXPECT_TRUE(range("[-7, 7]").min == -7.0 && range("[-7, 7]").max == 7.0);
  EXPECT_TRUE(range("[0, 1)").max_exclusive && !range("[0, 1)").min_exclusive);
  EXPECT_EQ(*range("(0, 1e4]").max, 1e4);
  EXPECT_FALSE(range("").min.has_value());
  for (const char* bad : {"0", "[0 1]", "(0, x]", ">", "[0, 1", "=> 0"})
    EXPECT_THROW((void)range(bad), std::logic_error) << bad;
}

TEST(Settings, InsertAfterPlacesSettingsAndRefusesAnUnknownAnchor) {
  io::Settings<Owner> k = owner_settings();
  io::Settings<Owner> extra;
  extra.add({.key = "box.extra", .doc = "x"}, &Owner::on);
  k.insert_after("box.on", extra);
  EXPECT_EQ(k.entries()[2].spec.key, "box.extra");
  EXPECT_THROW(k.insert_after("box.none", extra), std::logic_error);
}

TEST(CaseSettings, EveryGeometryHasItsSectionAndIsAnAllowedValue) {
  const io::Schema& schema = case_schema();
  const io::ParamSpec* g = schema.find("case.geometry");
  ASSERT_NE(g, nullptr);
  std::vector<std::string> names;
  for (const Geometry& geo : geometries()) {
    names.push_back(geo.name);
    EXPECT_NE(g->doc.find(geo.summary), std::string::npos) << geo.name;
    std::string section = geo.name;
    std::replace(section.begin(), section.end(), '-', '_');
    const bool has_section = std::any_of(schema.specs().begin(), schema.specs().end(), [&](const io::ParamSpec& s) {
      return s.key.starts_with(section + ".") && s.applies_if == "case.geometry=" + geo.name;
    });
    EXPECT_TRUE(has_section) << geo.name;
  }
  EXPECT_EQ(g->allowed, names);
}

TEST(CaseSettings, AnEmptyCaseFileBuildsTheDeclaredDefaults) {
  const CaseSetup c = build_case(io::read_case_text("", "empty.toml", case_schema()));
  const SchemeSettings d = case_scheme_defaults();
  EXPECT_EQ(c.geometry, CaseSetup{}.geometry);
  EXPECT_EQ(c.scheme.rho0, d.rho0);
  EXPECT_EQ(c.scheme.gravity, d.gravity);
  EXPECT_EQ(c.scheme.kernel, d.kernel);
  EXPECT_EQ(c.scheme.solver.type, d.solver.type);
  EXPECT_EQ(c.scheme.solver.amg_setup_interval, d.solver.amg_setup_interval);
  EXPECT_EQ(c.scheme.max_dt, d.max_dt);
  EXPECT_EQ(c.scheme.viscous_solver.tolerance, d.viscous_solver.tolerance);
  EXPECT_EQ(c.scheme.viscous_solver.max_iterations, c.scheme.solver.max_iterations);
  EXPECT_EQ(c.dummy_layers, CaseSetup{}.dummy_layers);
  EXPECT_EQ(c.output.picture_width, OutputPlan{}.picture_width);
  // The paper's tank turns clockwise at 1.5 rad/s (geometry::RevolvingTankSpec{}.omega).
  EXPECT_EQ(c.turn.omega, geometry::RevolvingTankSpec{}.omega);
}

TEST(CaseSettings, EnumerationsParseThroughTheirNameTables) {
  const std::string coarse = "discretisation.spacing=0.005";
  for (const auto& e : solver_type_names().entries()) {
    const auto c = build_case(load_case("revolving-tank", {"pressure.solver=" + e.name, coarse}));
    EXPECT_EQ(c.scheme.solver.type, e.value) << e.name;
  }
  for (const auto& e : kernel_names().entries()) {
    const auto c = build_case(load_case("revolving-tank", {"discretisation.kernel=" + e.name, coarse}));
    EXPECT_EQ(c.scheme.kernel, e.value) << e.name;
  }
  const auto ccw = build_case(load_case("revolving-tank", {"revolving_tank.direction=counter-clockwise", coarse}));
  EXPECT_EQ(ccw.turn.omega, 1.5);
  const auto cw = build_case(load_case("revolving-tank", {"revolving_tank.angular_velocity=2", coarse}));
  EXPECT_EQ(cw.turn.omega, -2.0);
}

}  // namespace
