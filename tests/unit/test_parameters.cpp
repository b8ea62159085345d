#include "isph/io/parameters.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "isph/core/error.hpp"

namespace {

using isph::InputError;
using isph::io::edit_distance;
using isph::io::Parameters;
using isph::io::ParamSpec;
using isph::io::ParamType;
using isph::io::read_case_file;
using isph::io::read_case_text;
using isph::io::Schema;
using isph::io::to_toml;
using ::testing::HasSubstr;
using ::testing::Not;

/// A small schema with one setting of every kind, a nested section and two
/// settings that apply only to one geometry each.
Schema test_schema() {
  Schema s;
  s.add({.key = "title", .type = ParamType::string, .default_toml = "\"untitled\"", .doc = "Name of the run"});
  s.add({.key = "case.geometry",
         .type = ParamType::string,
         .default_toml = "\"rectangular-tank\"",
         .allowed = {"rectangular-tank", "revolving-tank"},
         .doc = "Shape of the tank"});
  s.add({.key = "case.steps", .type = ParamType::integer, .default_toml = "100", .min = 1, .doc = "Number of steps"});
  s.add({.key = "case.verbose", .type = ParamType::boolean, .default_toml = "false", .doc = "Print every step"});
  s.add({.key = "discretisation.spacing",
         .type = ParamType::real,
         .default_toml = "0.001",
         .min = 0.0,
         .min_exclusive = true,
         .doc = "Particle spacing [m]"});
  s.add({.key = "discretisation.cfl",
         .type = ParamType::real,
         .default_toml = "0.25",
         .min = 0.0,
         .max = 1.0,
         .min_exclusive = true,
         .doc = "Courant number"});
  s.add({.key = "physics.gravity",
         .type = ParamType::real_vector,
         .default_toml = "[0.0, -9.81]",
         .vector_size = 2,
         .doc = "Gravity [m/s^2]"});
  s.add({.key = "physics.size",
         .type = ParamType::real_vector,
         .default_toml = "[1.0, 2.0]",
         .min = 0.0,
         .min_exclusive = true,
         .vector_size = 2,
         .doc = "Size of the domain [m]"});
  s.add({.key = "kernel.name",
         .type = ParamType::string,
         .default_toml = "\"cubic-spline\"",
         .allowed = {"cubic-spline", "wendland-c2"},
         .doc = "Smoothing kernel"});
  s.add({.key = "pressure.tolerance",
         .type = ParamType::real,
         .default_toml = "1e-8",
         .min = 0.0,
         .max = 1.0,
         .min_exclusive = true,
         .max_exclusive = true,
         .doc = "Relative residual of the pressure solve"});
  s.add({.key = "output.times", .type = ParamType::real_vector, .default_toml = "[0.5]", .doc = "Output times [s]"});
  s.add(
      {.key = "output.vtk.every", .type = ParamType::integer, .default_toml = "10", .doc = "Steps between VTK files"});
  s.add({.key = "tank.width",
         .type = ParamType::real,
         .default_toml = "1.0",
         .min = 0.0,
         .min_exclusive = true,
         .doc = "Width of the rectangular tank [m]",
         .applies_if = "case.geometry=rectangular-tank"});
  s.add({.key = "tank.omega",
         .type = ParamType::real,
         .default_toml = "2.0",
         .doc = "Angular velocity of the revolving tank [rad/s]",
         .applies_if = "case.geometry=revolving-tank"});
  return s;
}

/// The message of the InputError that reading `text` throws; fails the test if none.
std::string input_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)read_case_text(text, "case.toml", test_schema(), overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

/// The message of the std::logic_error that adding `spec` to the test schema throws.
std::string schema_error(const ParamSpec& spec) {
  Schema s = test_schema();
  try {
    s.add(spec);
  } catch (const std::logic_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no logic_error for key " << spec.key;
  return {};
}

// ---------------------------------------------------------------------------
// Defaults, values and origins

TEST(Parameters, EmptyFileGivesEveryApplicableDefault) {
  const Parameters p = read_case_text("", "case.toml", test_schema());
  EXPECT_EQ(p.source(), "case.toml");
  EXPECT_EQ(p.string("title"), "untitled");
  EXPECT_EQ(p.string("case.geometry"), "rectangular-tank");
  EXPECT_EQ(p.integer("case.steps"), 100);
  EXPECT_FALSE(p.boolean("case.verbose"));
  EXPECT_DOUBLE_EQ(p.real("discretisation.spacing"), 0.001);
  EXPECT_EQ(p.reals("physics.gravity"), (std::vector<double>{0.0, -9.81}));
  EXPECT_EQ(p.string("kernel.name"), "cubic-spline");
  EXPECT_EQ(p.integer("output.vtk.every"), 10);
  EXPECT_TRUE(p.has("tank.width"));
  EXPECT_FALSE(p.has("tank.omega"));  // applies only to the revolving tank
  EXPECT_FALSE(p.has("no.such.key"));
  for (const auto& [key, value] : p.values()) EXPECT_EQ(p.origin(key), "default") << key;
}

TEST(Parameters, FileValuesRecordTheirLine) {
  const std::string text =
      "title = \"dam break\"\n"
      "[case]\n"
      "steps = 20\n"
      "verbose = true\n"
      "[discretisation]\n"
      "spacing = 0.002\n"
      "[physics]\n"
      "gravity = [\n"
      "  0.0,\n"
      "  -1.0,\n"
      "]\n"
      "[output.vtk]\n"
      "every = 5\n";
  const Parameters p = read_case_text(text, "case.toml", test_schema());
  EXPECT_EQ(p.string("title"), "dam break");
  EXPECT_EQ(p.origin("title"), "case.toml:1");
  EXPECT_EQ(p.integer("case.steps"), 20);
  EXPECT_EQ(p.origin("case.steps"), "case.toml:3");
  EXPECT_TRUE(p.boolean("case.verbose"));
  EXPECT_DOUBLE_EQ(p.real("discretisation.spacing"), 0.002);
  EXPECT_EQ(p.origin("discretisation.spacing"), "case.toml:6");
  EXPECT_EQ(p.reals("physics.gravity"), (std::vector<double>{0.0, -1.0}));
  EXPECT_EQ(p.origin("physics.gravity"), "case.toml:8");
  EXPECT_EQ(p.integer("output.vtk.every"), 5);
  EXPECT_EQ(p.origin("output.vtk.every"), "case.toml:13");
  EXPECT_EQ(p.origin("discretisation.cfl"), "default");
}

TEST(Parameters, DottedAndInlineKeysAreRead) {
  const Parameters p =
      read_case_text("discretisation.spacing = 0.5\nkernel = { name = \"wendland-c2\" }\n", "case.toml", test_schema());
  EXPECT_DOUBLE_EQ(p.real("discretisation.spacing"), 0.5);
  EXPECT_EQ(p.string("kernel.name"), "wendland-c2");
}

TEST(Parameters, IntegersAreAcceptedAsReals) {
  const Parameters p =
      read_case_text("[discretisation]\nspacing = 1\n[physics]\ngravity = [0, -10]\n", "case.toml", test_schema());
  EXPECT_EQ(p.real("discretisation.spacing"), 1.0);
  EXPECT_EQ(p.reals("physics.gravity"), (std::vector<double>{0.0, -10.0}));
}

TEST(Parameters, ConditionalKeyAppliesWhenItsConditionHolds) {
  const Parameters p =
      read_case_text("[case]\ngeometry = \"revolving-tank\"\n[tank]\nomega = 3.5\n", "case.toml", test_schema());
  EXPECT_DOUBLE_EQ(p.real("tank.omega"), 3.5);
  EXPECT_EQ(p.origin("tank.omega"), "case.toml:4");
  EXPECT_FALSE(p.has("tank.width"));
}

TEST(Parameters, ConditionalKeyTakesItsDefaultWhenItApplies) {
  const Parameters p = read_case_text("[case]\ngeometry = \"revolving-tank\"\n", "case.toml", test_schema());
  EXPECT_DOUBLE_EQ(p.real("tank.omega"), 2.0);
  EXPECT_EQ(p.origin("tank.omega"), "default");
}

// ---------------------------------------------------------------------------
// Syntax errors

TEST(Parameters, SyntaxErrorNamesFileLineAndColumn) {
  const std::string message = input_error("[case]\nsteps = 3\nverbose = = true\n");
  EXPECT_THAT(message, HasSubstr("case.toml:3:11: TOML syntax error: "));
}

TEST(Parameters, DuplicateKeyIsASyntaxError) {
  EXPECT_THAT(input_error("[case]\nsteps = 3\nsteps = 4\n"), HasSubstr("case.toml:3:"));
  EXPECT_THAT(input_error("[case]\nsteps = 3\nsteps = 4\n"), HasSubstr("TOML syntax error"));
}

// ---------------------------------------------------------------------------
// Unknown keys

TEST(Parameters, UnknownKeySuggestsTheNearestKey) {
  EXPECT_EQ(input_error("[case]\nsteps = 3\n\n[pressure]\ntolerence = 1e-6\n"),
            "case.toml:5: unknown key 'pressure.tolerence'; did you mean 'pressure.tolerance'?");
}

TEST(Parameters, UnknownSectionIsReportedThroughItsKey) {
  EXPECT_EQ(input_error("[presure]\ntolerance = 1e-6\n"),
            "case.toml:2: unknown key 'presure.tolerance'; did you mean 'pressure.tolerance'?");
}

TEST(Parameters, EmptyUnknownSectionSuggestsASection) {
  EXPECT_EQ(input_error("[kernal]\n"), "case.toml:1: unknown key 'kernal'; did you mean 'kernel'?");
}

TEST(Parameters, EmptyTableNamedLikeAMisspeltSettingSuggestsTheSetting) {
  EXPECT_EQ(input_error("[discretisation.spacng]\n"),
            "case.toml:1: unknown key 'discretisation.spacng'; did you mean 'discretisation.spacing'?");
}

TEST(Parameters, KeyInTheWrongSectionSuggestsWhereItBelongs) {
  EXPECT_EQ(input_error("[case]\nspacing = 0.1\n"),
            "case.toml:2: unknown key 'case.spacing'; did you mean 'discretisation.spacing'?");
  EXPECT_EQ(input_error("tolerance = 0.1\n"),
            "case.toml:1: unknown key 'tolerance'; did you mean 'pressure.tolerance'?");
}

TEST(Parameters, UnknownKeyWithNothingCloseHasNoSuggestion) {
  EXPECT_EQ(input_error("[case]\nxylophone_quartet = 1\n"), "case.toml:2: unknown key 'case.xylophone_quartet'");
}

TEST(Parameters, ShortUnknownNamesAreNotMatchedAcrossSections) {
  EXPECT_EQ(input_error("[foo]\n"), "case.toml:1: unknown key 'foo'");
  EXPECT_EQ(input_error("a.b.c = 1\n"), "case.toml:1: unknown key 'a.b.c'");
}

TEST(Parameters, FirstProblemInTheFileIsReported) {
  // toml++ sorts keys; the report must still follow the file.
  EXPECT_THAT(input_error("zzz = 1\naaa = 2\n"), HasSubstr("case.toml:1: unknown key 'zzz'"));
}

// ---------------------------------------------------------------------------
// Types

TEST(Parameters, WrongTypeNamesKeyAndBothTypes) {
  EXPECT_EQ(input_error("[case]\nsteps = 3\n\n[discretisation]\nspacing = \"small\"\n"),
            "case.toml:5: key 'discretisation.spacing' must be a real number, got string");
  EXPECT_EQ(input_error("[case]\nverbose = 1\n"),
            "case.toml:2: key 'case.verbose' must be a boolean (true or false), got integer");
  EXPECT_EQ(input_error("[kernel]\nname = 3\n"), "case.toml:2: key 'kernel.name' must be a string, got integer");
  EXPECT_EQ(input_error("[physics]\ngravity = 9.81\n"),
            "case.toml:2: key 'physics.gravity' must be an array of 2 real numbers, got real number");
}

TEST(Parameters, RealsAreNotAcceptedAsIntegers) {
  EXPECT_EQ(input_error("[case]\nsteps = 10.0\n"), "case.toml:2: key 'case.steps' must be an integer, got real number");
}

TEST(Parameters, VectorLengthAndElementsAreChecked) {
  EXPECT_EQ(input_error("[physics]\ngravity = [0.0, -9.81, 0.0]\n"),
            "case.toml:2: key 'physics.gravity' must be an array of 2 real numbers, got an array of 3");
  EXPECT_EQ(input_error("[physics]\ngravity = [0.0, \"down\"]\n"),
            "case.toml:2: key 'physics.gravity' must be an array of 2 real numbers, but element 2 is a string");
  EXPECT_EQ(input_error("[output]\ntimes = []\n"),
            "case.toml:2: key 'output.times' must be a non-empty array of real numbers, got an empty array");
  const Parameters p = read_case_text("[output]\ntimes = [1, 2.5, 4]\n", "case.toml", test_schema());
  EXPECT_EQ(p.reals("output.times"), (std::vector<double>{1.0, 2.5, 4.0}));
}

TEST(Parameters, TableWhereAValueIsExpected) {
  EXPECT_EQ(input_error("[discretisation.spacing]\nvalue = 1.0\n"),
            "case.toml:1: key 'discretisation.spacing' must be a real number, got table");
  EXPECT_EQ(input_error("[discretisation]\nspacing = { value = 1.0 }\n"),
            "case.toml:2: key 'discretisation.spacing' must be a real number, got table");
}

TEST(Parameters, ValueWhereASectionIsExpected) {
  EXPECT_EQ(input_error("kernel = \"wendland-c2\"\n"),
            "case.toml:1: key 'kernel' is a section and must be a table of settings, got string");
  EXPECT_EQ(input_error("[output]\nvtk = 5\n"),
            "case.toml:2: key 'output.vtk' is a section and must be a table of settings, got integer");
}

// ---------------------------------------------------------------------------
// Ranges and allowed values

TEST(Parameters, OutOfRangeShowsValueAndBound) {
  EXPECT_EQ(input_error("[case]\nsteps = 3\n\n[discretisation]\nspacing = -0.001\n"),
            "case.toml:5: key 'discretisation.spacing' = -0.001 is out of range: must be > 0");
  EXPECT_EQ(input_error("[case]\nsteps = 0\n"), "case.toml:2: key 'case.steps' = 0 is out of range: must be >= 1");
  EXPECT_EQ(input_error("[discretisation]\ncfl = 0\n"),
            "case.toml:2: key 'discretisation.cfl' = 0.0 is out of range: must be in (0, 1]");
  EXPECT_EQ(input_error("[pressure]\ntolerance = 1\n"),
            "case.toml:2: key 'pressure.tolerance' = 1.0 is out of range: must be in (0, 1)");
}

TEST(Parameters, BoundsAreInclusiveUnlessExclusive) {
  const Parameters p = read_case_text("[discretisation]\ncfl = 1\n[case]\nsteps = 1\n", "case.toml", test_schema());
  EXPECT_EQ(p.real("discretisation.cfl"), 1.0);
  EXPECT_EQ(p.integer("case.steps"), 1);
}

TEST(Parameters, UpperBoundOnlyIsRendered) {
  Schema s;
  s.add({.key = "a.b", .type = ParamType::real, .default_toml = "0.0", .max = 1.5, .max_exclusive = true});
  s.add({.key = "a.c", .type = ParamType::integer, .default_toml = "0", .max = 4});
  try {
    (void)read_case_text("[a]\nb = 2.0\n", "x", s);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x:2: key 'a.b' = 2.0 is out of range: must be < 1.5");
  }
  try {
    (void)read_case_text("[a]\nc = 5\n", "x", s);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x:2: key 'a.c' = 5 is out of range: must be <= 4");
  }
}

TEST(Parameters, EveryVectorComponentIsRangeChecked) {
  EXPECT_EQ(input_error("[physics]\nsize = [1.0, -2.0]\n"),
            "case.toml:2: key 'physics.size' = [1.0, -2.0] is out of range: every component must be > 0");
}

TEST(Parameters, NonFiniteRealsAreRejected) {
  EXPECT_EQ(input_error("[physics]\ngravity = [0.0, nan]\n"),
            "case.toml:2: key 'physics.gravity' element 2 must be a finite number, got nan");
  EXPECT_EQ(input_error("[tank]\nwidth = inf\n"), "case.toml:2: key 'tank.width' must be a finite number, got inf");
  // No range at all still rejects them.
  EXPECT_THAT(input_error("[case]\ngeometry = \"revolving-tank\"\n[tank]\nomega = -inf\n"),
              HasSubstr("case.toml:4: key 'tank.omega' must be a finite number"));
}

TEST(Parameters, StringOutsideTheAllowedList) {
  EXPECT_EQ(input_error("[kernel]\nname = \"gauss\"\n"),
            "case.toml:2: key 'kernel.name' = 'gauss' is not allowed; allowed values: cubic-spline, wendland-c2");
}

// ---------------------------------------------------------------------------
// Conditions

TEST(Parameters, KeyThatDoesNotApplyIsAnError) {
  EXPECT_EQ(input_error("[case]\ngeometry = \"revolving-tank\"\n[tank]\nwidth = 2.0\n"),
            "case.toml:4: key 'tank.width' does not apply when case.geometry = 'revolving-tank' "
            "(it applies when case.geometry = 'rectangular-tank')");
  // The default geometry is rectangular, so omega does not apply either.
  EXPECT_EQ(input_error("[tank]\nomega = 1.0\n"),
            "case.toml:2: key 'tank.omega' does not apply when case.geometry = 'rectangular-tank' "
            "(it applies when case.geometry = 'revolving-tank')");
}

TEST(Parameters, ConditionUsesTheOverriddenValue) {
  EXPECT_EQ(input_error("[tank]\nwidth = 2.0\n", {"case.geometry=revolving-tank"}),
            "case.toml:2: key 'tank.width' does not apply when case.geometry = 'revolving-tank' "
            "(it applies when case.geometry = 'rectangular-tank')");
  const Parameters p =
      read_case_text("[tank]\nomega = 1.0\n", "case.toml", test_schema(), {"case.geometry=revolving-tank"});
  EXPECT_DOUBLE_EQ(p.real("tank.omega"), 1.0);
  EXPECT_EQ(p.origin("case.geometry"), "--set");
}

TEST(Parameters, OverrideOfAKeyThatDoesNotApply) {
  EXPECT_EQ(input_error("", {"tank.omega=1.0"}),
            "--set tank.omega=1.0: key 'tank.omega' does not apply when case.geometry = 'rectangular-tank' "
            "(it applies when case.geometry = 'revolving-tank')");
}

TEST(Parameters, BooleanCondition) {
  Schema s;
  s.add({.key = "log.on", .type = ParamType::boolean, .default_toml = "false"});
  s.add({.key = "log.every", .type = ParamType::integer, .default_toml = "1", .applies_if = "log.on=true"});
  EXPECT_FALSE(read_case_text("", "x", s).has("log.every"));
  EXPECT_EQ(read_case_text("[log]\non = true\nevery = 4\n", "x", s).integer("log.every"), 4);
  try {
    (void)read_case_text("[log]\nevery = 4\n", "x", s);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x:2: key 'log.every' does not apply when log.on = false (it applies when log.on = true)");
  }
}

// ---------------------------------------------------------------------------
// --set overrides

TEST(Parameters, OverridesWinOverTheFile) {
  const Parameters p = read_case_text("[discretisation]\nspacing = 0.01\n", "case.toml", test_schema(),
                                      {"discretisation.spacing=0.002", "case.steps=7", "case.verbose=true",
                                       "physics.gravity=[0, -1.5]", "title=\"a b\""});
  EXPECT_DOUBLE_EQ(p.real("discretisation.spacing"), 0.002);
  EXPECT_EQ(p.origin("discretisation.spacing"), "--set");
  EXPECT_EQ(p.integer("case.steps"), 7);
  EXPECT_TRUE(p.boolean("case.verbose"));
  EXPECT_EQ(p.reals("physics.gravity"), (std::vector<double>{0.0, -1.5}));
  EXPECT_EQ(p.string("title"), "a b");
  EXPECT_EQ(p.origin("discretisation.cfl"), "default");
}

TEST(Parameters, LaterOverrideWins) {
  const Parameters p = read_case_text("", "case.toml", test_schema(), {"case.steps=7", "case.steps=8"});
  EXPECT_EQ(p.integer("case.steps"), 8);
}

TEST(Parameters, BareWordOverrideIsAString) {
  const Parameters p =
      read_case_text("", "case.toml", test_schema(), {"kernel.name=wendland-c2", "title=run.2/a", "title = spaced"});
  EXPECT_EQ(p.string("kernel.name"), "wendland-c2");
  EXPECT_EQ(p.string("title"), "spaced");
}

TEST(Parameters, OverrideWithoutEqualsSign) {
  EXPECT_EQ(input_error("", {"discretisation.spacing"}), "--set discretisation.spacing: expected KEY=VALUE");
  EXPECT_EQ(input_error("", {"=3"}), "--set =3: expected KEY=VALUE");
  EXPECT_EQ(input_error("", {"case.steps="}), "--set case.steps=: expected KEY=VALUE");
}

TEST(Parameters, OverrideWithUnknownKey) {
  EXPECT_EQ(input_error("", {"pressure.tolerence=1e-6"}),
            "--set pressure.tolerence=1e-6: unknown key 'pressure.tolerence'; did you mean 'pressure.tolerance'?");
  EXPECT_EQ(input_error("", {"kernel=3"}),
            "--set kernel=3: key 'kernel' is a section, not a setting; set one of its keys instead");
}

TEST(Parameters, OverrideWithBadTypeOrRange) {
  EXPECT_EQ(input_error("", {"discretisation.spacing=abc"}),
            "--set discretisation.spacing=abc: key 'discretisation.spacing' must be a real number, got string");
  EXPECT_EQ(input_error("", {"discretisation.spacing=-1"}),
            "--set discretisation.spacing=-1: key 'discretisation.spacing' = -1.0 is out of range: must be > 0");
  EXPECT_EQ(input_error("", {"case.steps=2.5"}),
            "--set case.steps=2.5: key 'case.steps' must be an integer, got real number");
  EXPECT_EQ(
      input_error("", {"kernel.name=gauss"}),
      "--set kernel.name=gauss: key 'kernel.name' = 'gauss' is not allowed; allowed values: cubic-spline, wendland-c2");
}

TEST(Parameters, OverrideThatIsNotTomlNorAWord) {
  EXPECT_THAT(input_error("", {"physics.gravity=[0.0,"}),
              HasSubstr("--set physics.gravity=[0.0,: key 'physics.gravity': cannot read '[0.0,' as a TOML value: "));
  EXPECT_THAT(input_error("", {"title=two words"}), HasSubstr("--set title=two words: key 'title': cannot read"));
}

TEST(Parameters, OverrideCannotSmuggleInMoreKeys) {
  EXPECT_EQ(input_error("", {"case.steps=3\nother = 4"}),
            "--set case.steps=3\nother = 4: key 'case.steps': '3\nother = 4' is not a single TOML value");
}

TEST(Parameters, FileErrorsComeBeforeOverrides) {
  EXPECT_THAT(input_error("[case]\nsteps = 0\n", {"case.steps=5"}), HasSubstr("case.toml:2:"));
}

// ---------------------------------------------------------------------------
// Writing the resolved case

TEST(Parameters, ToTomlListsEverySettingWithItsDocumentation) {
  const Schema s = test_schema();
  const std::string text = to_toml(read_case_text("", "case.toml", s), s);
  EXPECT_THAT(text, HasSubstr("# Name of the run\ntitle = \"untitled\"\n"));
  EXPECT_LT(text.find("title ="), text.find('['));  // top-level keys before any section
  EXPECT_THAT(text, HasSubstr("[discretisation]\n# Particle spacing [m]\n# range: > 0\nspacing = 0.001\n"));
  EXPECT_THAT(text, HasSubstr("# Courant number\n# range: in (0, 1]\ncfl = 0.25\n"));
  EXPECT_THAT(text, HasSubstr("# allowed: cubic-spline, wendland-c2\nname = \"cubic-spline\"\n"));
  EXPECT_THAT(text, HasSubstr("# range: > 0 (each component)\nsize = [1.0, 2.0]\n"));
  EXPECT_THAT(text, HasSubstr("[output.vtk]\n"));
  EXPECT_THAT(text, HasSubstr("# applies when case.geometry = 'rectangular-tank'\nwidth = 1.0\n"));
  EXPECT_THAT(text, HasSubstr("verbose = false\n"));
  EXPECT_THAT(text, HasSubstr("steps = 100\n"));
  EXPECT_THAT(text, Not(HasSubstr("omega")));  // does not apply
  // Sections in schema order of first appearance.
  EXPECT_LT(text.find("[case]"), text.find("[discretisation]"));
  EXPECT_LT(text.find("[discretisation]"), text.find("[physics]"));
  EXPECT_LT(text.find("[output]"), text.find("[output.vtk]"));
  EXPECT_LT(text.find("[output.vtk]"), text.find("[tank]"));
}

TEST(Parameters, ToTomlRoundTripsExactly) {
  const Schema s = test_schema();
  const std::string text =
      "title = \"quote \\\" backslash \\\\ tab \\t newline \\n bell \\u0007 caf\\u00e9\"\n"
      "[case]\ngeometry = \"revolving-tank\"\nsteps = 123456789\nverbose = true\n"
      "[discretisation]\nspacing = 0.30000000000000004\ncfl = 1\n"
      "[physics]\ngravity = [1e-300, -1e22]\nsize = [0.1, 123456.789]\n"
      "[pressure]\ntolerance = 2.2250738585072014e-308\n"
      "[output]\ntimes = [0.0, 1.0, 2.5]\n"
      "[tank]\nomega = -0.0\n";
  const Parameters p = read_case_text(text, "case.toml", s);
  const std::string written = to_toml(p, s);
  EXPECT_THAT(written, HasSubstr("cfl = 1.0\n"));  // integral reals stay reals
  const Parameters q = read_case_text(written, "x", s);
  EXPECT_EQ(q.values(), p.values());
  EXPECT_TRUE(std::signbit(q.real("tank.omega")));
  EXPECT_EQ(to_toml(q, s), written);
}

TEST(Parameters, ToTomlPutsASectionBeforeItsSubsections) {
  Schema s;
  s.add({.key = "a.b.x", .type = ParamType::integer, .default_toml = "1"});
  s.add({.key = "a.y", .type = ParamType::integer, .default_toml = "2"});
  s.add({.key = "z", .type = ParamType::integer, .default_toml = "3"});
  const Parameters p = read_case_text("", "x", s);
  const std::string text = to_toml(p, s);
  EXPECT_EQ(text, "z = 3\n\n[a]\ny = 2\n\n[a.b]\nx = 1\n");
  EXPECT_EQ(read_case_text(text, "x", s).values(), p.values());
}

TEST(Parameters, ToTomlOfDefaultsRoundTrips) {
  const Schema s = test_schema();
  const Parameters p = read_case_text("", "case.toml", s);
  EXPECT_EQ(read_case_text(to_toml(p, s), "x", s).values(), p.values());
}

// ---------------------------------------------------------------------------
// Reading files

TEST(Parameters, ReadCaseFileUsesThePathInMessagesAndOrigins) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "isph_test_parameters_case.toml";
  {
    std::ofstream out(path);
    out << "[case]\nsteps = 42\n";
  }
  const Parameters p = read_case_file(path, test_schema());
  EXPECT_EQ(p.integer("case.steps"), 42);
  EXPECT_EQ(p.origin("case.steps"), path.string() + ":2");
  EXPECT_EQ(p.source(), path.string());
  {
    std::ofstream out(path);
    out << "[case]\nstep = 42\n";
  }
  try {
    (void)read_case_file(path, test_schema());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":2: unknown key 'case.step'; did you mean 'case.steps'?");
  }
  std::filesystem::remove(path);
}

TEST(Parameters, MissingCaseFile) {
  try {
    (void)read_case_file("no/such/dir/case.toml", test_schema());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "cannot open case file 'no/such/dir/case.toml': No such file or directory");
  }
}

TEST(Parameters, DirectoryIsNotACaseFile) {
  try {
    (void)read_case_file(testing::TempDir(), test_schema());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open case file '"));
    EXPECT_THAT(e.what(), HasSubstr("': is a directory"));
  }
}

// ---------------------------------------------------------------------------
// Programming errors

TEST(Parameters, GettersThrowLogicErrorForUnknownKeysAndWrongTypes) {
  const Parameters p = read_case_text("", "case.toml", test_schema());
  EXPECT_THROW((void)p.real("no.such.key"), std::logic_error);
  EXPECT_THROW((void)p.real("tank.omega"), std::logic_error);  // does not apply
  EXPECT_THROW((void)p.origin("tank.omega"), std::logic_error);
  EXPECT_THROW((void)p.integer("discretisation.spacing"), std::logic_error);
  EXPECT_THROW((void)p.real("case.steps"), std::logic_error);  // an integer is not a real here
  EXPECT_THROW((void)p.boolean("title"), std::logic_error);
  EXPECT_THROW((void)p.string("case.verbose"), std::logic_error);
  EXPECT_THROW((void)p.reals("discretisation.spacing"), std::logic_error);
  try {
    (void)p.integer("discretisation.spacing");
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "Parameters: key 'discretisation.spacing' holds a real number, not an integer");
  }
  // Input errors and programming errors must stay apart.
  EXPECT_THROW((void)p.real("no.such.key"), std::logic_error);
  try {
    (void)p.real("no.such.key");
  } catch (const InputError&) {
    ADD_FAILURE() << "a programming error reported as an input error";
  } catch (const std::logic_error&) {
  }
}

TEST(Parameters, SetReplacesAnExistingValue) {
  Parameters p;
  p.set("a.b", 1.0, "default");
  p.set("a.b", 2.0, "--set");
  EXPECT_EQ(p.values().size(), 1U);
  EXPECT_EQ(p.real("a.b"), 2.0);
  EXPECT_EQ(p.origin("a.b"), "--set");
}

TEST(Schema, FindReturnsTheSpec) {
  const Schema s = test_schema();
  ASSERT_NE(s.find("kernel.name"), nullptr);
  EXPECT_EQ(s.find("kernel.name")->type, ParamType::string);
  EXPECT_EQ(s.find("kernel"), nullptr);
  EXPECT_EQ(s.find("kernel.nam"), nullptr);
}

TEST(Schema, DuplicateKey) {
  EXPECT_THAT(schema_error({.key = "case.steps", .type = ParamType::integer, .default_toml = "1"}),
              HasSubstr("key 'case.steps': declared twice"));
}

TEST(Schema, KeyCannotBeBothValueAndSection) {
  EXPECT_THAT(schema_error({.key = "case.steps.max", .type = ParamType::integer, .default_toml = "1"}),
              HasSubstr("'case.steps' is a setting, so it cannot also be a section"));
  EXPECT_THAT(schema_error({.key = "output.vtk", .type = ParamType::integer, .default_toml = "1"}),
              HasSubstr("it is already a section"));
  EXPECT_THAT(schema_error({.key = "output", .type = ParamType::integer, .default_toml = "1"}),
              HasSubstr("it is already a section"));
}

TEST(Schema, BadKeys) {
  EXPECT_THAT(schema_error({.key = "", .default_toml = "1.0"}), HasSubstr("not a dotted key"));
  EXPECT_THAT(schema_error({.key = "a..b", .default_toml = "1.0"}), HasSubstr("not a dotted key"));
  EXPECT_THAT(schema_error({.key = "a b", .default_toml = "1.0"}), HasSubstr("not a dotted key"));
}

TEST(Schema, DefaultMustParse) {
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = ""}), HasSubstr("bad default"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "[1.0,"}),
              HasSubstr("bad default"));
  // A bare word is fine for --set, but a default must be a TOML literal.
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::string, .default_toml = "word"}),
              HasSubstr("bad default"));
}

TEST(Schema, DefaultMustHaveTheRightType) {
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "\"1.0\""}),
              HasSubstr("must be a real number, got string"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::integer, .default_toml = "1.0"}),
              HasSubstr("must be an integer, got real number"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real_vector, .default_toml = "[1.0]", .vector_size = 2}),
              HasSubstr("must be an array of 2 real numbers, got an array of 1"));
}

TEST(Schema, DefaultMustSatisfyItsOwnLimits) {
  EXPECT_THAT(
      schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "0.0", .min = 0.0, .min_exclusive = true}),
      HasSubstr("is out of range: must be > 0"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "nan"}),
              HasSubstr("must be a finite number"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::string, .default_toml = "\"c\"", .allowed = {"a", "b"}}),
              HasSubstr("is not allowed; allowed values: a, b"));
}

TEST(Schema, InconsistentSpecs) {
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::string, .default_toml = "\"a\"", .min = 0.0}),
              HasSubstr("bounds are only for numbers"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "1.0", .allowed = {"a"}}),
              HasSubstr("allowed values are only for strings"));
  EXPECT_THAT(schema_error({.key = "new.x", .type = ParamType::real, .default_toml = "1.0", .min = 2.0, .max = 1.0}),
              HasSubstr("min is above max"));
}

TEST(Schema, BadConditions) {
  EXPECT_THAT(schema_error({.key = "new.x", .default_toml = "1.0", .applies_if = "case.geometry"}),
              HasSubstr("must be written KEY=VALUE"));
  EXPECT_THAT(schema_error({.key = "new.x", .default_toml = "1.0", .applies_if = "case.shape=round"}),
              HasSubstr("refers to 'case.shape', which is not declared before it"));
  EXPECT_THAT(schema_error({.key = "new.x", .default_toml = "1.0", .applies_if = "case.geometry=round-tank"}),
              HasSubstr("is not allowed"));
  EXPECT_THAT(schema_error({.key = "new.x", .default_toml = "1.0", .applies_if = "tank.width=1.0"}),
              HasSubstr("which does not always apply"));
}

TEST(EditDistance, Levenshtein) {
  EXPECT_EQ(edit_distance("", ""), 0U);
  EXPECT_EQ(edit_distance("abc", ""), 3U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("tolerence", "tolerance"), 1U);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2U);
}

}  // namespace

// ---------------------------------------------------------------------------
// Comparing a stored resolved case with the current settings (restarts)

namespace {

/// The test schema with one more key: the schema of a later version.
Schema later_schema() {
  Schema s = test_schema();
  s.add({.key = "case.added", .type = ParamType::integer, .default_toml = "3", .doc = "A key added later"});
  return s;
}

}  // namespace

TEST(SameSettings, AStoredCaseWithoutAKeyAddedSinceMatchesItsDefault) {
  const std::string stored = to_toml(read_case_text("[case]\nsteps = 7\n", "case.toml", test_schema()), test_schema());
  const Parameters now = read_case_text(stored, "case.toml", later_schema());
  std::string why;
  EXPECT_NE(stored, to_toml(now, later_schema()));  // the texts differ: the new key is written
  EXPECT_TRUE(isph::io::same_settings(stored, now, later_schema(), &why)) << why;
}

TEST(SameSettings, DocCommentsDoNotCount) {
  const Parameters now = read_case_text("[case]\nsteps = 7\n", "case.toml", test_schema());
  EXPECT_TRUE(isph::io::same_settings("# another comment\n[case]\nsteps = 7  # seven\n", now, test_schema()));
}

TEST(SameSettings, AChangedValueIsNamed) {
  const Parameters now = read_case_text("[case]\nsteps = 7\n", "case.toml", later_schema());
  std::string why;
  EXPECT_FALSE(isph::io::same_settings("[case]\nsteps = 7\nadded = 4\n", now, later_schema(), &why));
  EXPECT_THAT(why, HasSubstr("'case.added' is 4 there and 3 here"));
  EXPECT_FALSE(isph::io::same_settings("[case]\nsteps = 8\n", now, later_schema(), &why));
  EXPECT_THAT(why, HasSubstr("case.steps"));
}

TEST(SameSettings, AStoredKeyTheSchemaNoLongerHasIsRefusedWithTheReadersMessage) {
  const Parameters now = read_case_text("", "case.toml", test_schema());
  std::string why;
  EXPECT_FALSE(isph::io::same_settings("[case]\nremoved = 1\n", now, test_schema(), &why));
  EXPECT_THAT(why, HasSubstr("case.removed"));
}
