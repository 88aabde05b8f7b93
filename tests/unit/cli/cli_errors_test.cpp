// Runs every program with bad arguments (a bad number, an unknown option, a missing value and
// the program's range checks) and checks the documented exit status and that stderr names the
// option and the reason; --help exits 0 and valid arguments get past the parser (issue 19).
// One table row per case, each its own ctest test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/read_text.hpp"
#include "tests/support/run_program.hpp"

namespace {

struct Case {
  std::string name;                  // test name suffix
  std::string program;               // path of the executable
  std::string args;                  // shell words after it
  int status;                        // expected exit status
  std::vector<std::string> err_has;  // substrings stderr must contain (in any order)
  std::vector<std::string> out_has;  // substrings stdout must contain
};

// gtest prints the parameter in the test's name (ctest lists it): the case name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

struct Result {
  int status{-1};
  std::string out;
  std::string err;
};

Result run(const Case& c) {
  const std::string err_path = testing::TempDir() + "cli_errors_" + c.name + "_" +
                               std::to_string(static_cast<long>(::getpid())) + ".err";
  const std::string cmd = "'" + c.program + "' " + c.args + " </dev/null 2>'" + err_path + "'";
  const dp::test::ProgramResult p = dp::test::run_program(cmd);
  Result r{p.status, p.out, dp::test::read_text(err_path)};
  std::remove(err_path.c_str());
  return r;
}

std::string src(const std::string& rel) {
  return std::string("'") + DP_CLI_SOURCE_DIR + "/" + rel + "'";
}

[[maybe_unused]] std::string tmp(const std::string& name) {
  return "'" + testing::TempDir() + "cli_errors_" + name + "_" +
         std::to_string(static_cast<long>(::getpid())) + "'";
}

// No CAN interface of these names exists: valid arguments fail later, opening the bus (exit 1).
const std::string kNoBus = "--sensor-if dpclinone0 --control-if dpclinone1";

std::vector<Case> cases() {
  std::vector<Case> v;
  // Firmware programs (getopt_long, firmware/programs/cli_options.hpp): usage errors exit 2.
  const std::string dpfw = DP_CLI_DPFW;
  v.push_back({"dpfw_bad_number",
               dpfw,
               "--duration-s 12abc",
               2,
               {"dpfw: --duration-s: \"12abc\" is not a number", "usage: dpfw"},
               {}});
  v.push_back({"dpfw_unknown_option", dpfw, "--foo", 2, {"dpfw: unknown option --foo"}, {}});
  v.push_back(
      {"dpfw_missing_value", dpfw, "--period-ms", 2, {"dpfw: missing value for --period-ms"}, {}});
  v.push_back({"dpfw_out_of_range",
               dpfw,
               "--period-ms 0.5",
               2,
               {"dpfw: --period-ms: \"0.5\" is out of range (expected a number >= 1)"},
               {}});
  v.push_back({"dpfw_time_scale_range",
               dpfw,
               "--time-scale 5000",
               2,
               {"--time-scale: \"5000\" is out of range"},
               {}});
  v.push_back({"dpfw_infinite", dpfw, "--duration-s inf", 2, {"\"inf\" is not a number"}, {}});
  v.push_back({"dpfw_flag_with_value",
               dpfw,
               "--no-realtime=1",
               2,
               {"dpfw: --no-realtime takes no value"},
               {}});
  v.push_back({"dpfw_ambiguous", dpfw, "--c x", 2, {"dpfw: ambiguous option --c"}, {}});
  v.push_back({"dpfw_operand", dpfw, "stray", 2, {"dpfw: unexpected argument 'stray'"}, {}});
  v.push_back({"dpfw_help", dpfw, "--help", 0, {}, {"usage: dpfw", "--duration-s"}});
  v.push_back({"dpfw_version", dpfw, "--version", 0, {}, {"dpfw 0.1.0+"}});
  const std::string vessel = src("firmware/config/vessels/paper_ship_76m");
  // Valid arguments but no bus keys (issue 16): the start is refused naming the key file.
  v.push_back(
      {"dpfw_no_keys",
       dpfw,
       "--vessel " + vessel + " " + kNoBus +
           " --key-dir /nonexistent-dpfw-keys --period-ms 100 --duration-s 0.1 --no-realtime",
       2,
       {"dpfw: bus key /nonexistent-dpfw-keys/operator.key no such file (generate the keys "
        "with dpfw-keygen); dpfw does not start without its keys"},
       {}});
  // The vessel package (issue 14): none given and none installed, one that is not there, the
  // verdict of --check-vessel.
  v.push_back({"dpfw_no_vessel",
               dpfw,
               kNoBus + " --duration-s 0.1 --no-realtime",
               2,
               {"package.json: cannot open the file", "dpfw: no vessel package: give --vessel DIR"},
               {}});
  v.push_back({"dpfw_vessel_missing",
               dpfw,
               "--vessel /nonexistent/vessel " + kNoBus,
               2,
               {"vessel package '/nonexistent/vessel': package.json: cannot open the file"},
               {}});
  v.push_back({"dpfw_check_vessel",
               dpfw,
               "--check-vessel " + vessel,
               0,
               {},
               {"vessel package ", ": OK", "7 thrusters", "controller nmpc_constrained",
                "datum 60.00000 deg N, 2.50000 deg E, follows the ship in STANDBY beyond 1000 m",
                "sensor gnss 1: address 10 until it claims, NAME 0xC0789100FFC186A1 (class 60 "
                "function 145, manufacturer 2046, unique number 100001, instance 0)",
                "sensor wind: address 40 until it claims"}});
  v.push_back({"dpfw_check_vessel_bad",
               dpfw,
               "--check-vessel /nonexistent/vessel",
               2,
               {"package.json: cannot open the file"},
               {"REFUSED"}});
  v.push_back({"dpfw_check_vessel_datum",
               dpfw,
               "--check-vessel " + vessel + " --datum -33.86,151.21",
               0,
               {},
               {"datum -33.86000 deg N, 151.21000 deg E, fixed"}});
  v.push_back({"dpfw_datum_out_of_range",
               dpfw,
               "--datum 95,2.5",
               2,
               {"dpfw: --datum latitude: \"95\" is out of range"},
               {}});
  v.push_back({"dpfw_datum_no_comma",
               dpfw,
               "--datum 60",
               2,
               {"dpfw: --datum: \"60\": expected LAT,LON in degrees"},
               {}});
  v.push_back({"dpfw_check_and_vessel",
               dpfw,
               "--check-vessel " + vessel + " --vessel " + vessel,
               2,
               {"--check-vessel and --vessel: give one package"},
               {}});

  const std::string dpctl = DP_CLI_DPCTL;
  v.push_back({"dpctl_bad_number",
               dpctl,
               "--timeout-s 5x engage",
               2,
               {"dpctl: --timeout-s: \"5x\" is not a number"},
               {}});
  v.push_back(
      {"dpctl_unknown_option", dpctl, "--foo engage", 2, {"dpctl: unknown option --foo"}, {}});
  v.push_back({"dpctl_missing_value", dpctl, "--if", 2, {"dpctl: missing value for --if"}, {}});
  v.push_back({"dpctl_timeout_range",
               dpctl,
               "--timeout-s 0 engage",
               2,
               {"dpctl: --timeout-s: \"0\" is out of range (expected a number > 0)"},
               {}});
  v.push_back({"dpctl_no_command", dpctl, "", 2, {"dpctl: missing command"}, {}});
  v.push_back({"dpctl_unknown_command",
               dpctl,
               "fly",
               2,
               {"dpctl: unknown command 'fly'", "reset-thrusters"},
               {}});
  v.push_back({"dpctl_reset_thrusters_operand",
               dpctl,
               "reset-thrusters 3",
               2,
               {"dpctl: reset-thrusters: unexpected argument '3'"},
               {}});
  v.push_back({"dpctl_setpoint_bad_operand",
               dpctl,
               "setpoint 1 x 3",
               2,
               {"dpctl: setpoint E_M: \"x\" is not a number"},
               {}});
  v.push_back({"dpctl_setpoint_operand_count",
               dpctl,
               "setpoint 1 2",
               2,
               {"dpctl: setpoint: expected N_M E_M HEADING_DEG, got 2 operands"},
               {}});
  v.push_back({"dpctl_setpoint_range", dpctl, "setpoint 5000 0 0", 2, {"+-3276 m"}, {}});
  v.push_back({"dpctl_goto_operand_count",
               dpctl,
               "goto 60.1 2.5",
               2,
               {"dpctl: goto: expected LAT_DEG LON_DEG HEADING_DEG, got 2 operands"},
               {}});
  v.push_back({"dpctl_goto_bad_operand",
               dpctl,
               "goto 60.1 2.5e 0",
               2,
               {"dpctl: goto LON_DEG: \"2.5e\" is not a number"},
               {}});
  v.push_back({"dpctl_goto_range",
               dpctl,
               "goto 89.5 2.5 0",
               2,
               {"dpctl: goto: latitude within +-89 deg and longitude within +-180 deg"},
               {}});
  v.push_back({"dpctl_status_unknown_option",
               dpctl,
               "status --follw",
               2,
               {"dpctl status: unknown option --follw"},
               {}});
  // move (issue 14): offsets from the present estimate.
  v.push_back({"dpctl_ack_nothing",
               dpctl,
               "ack",
               2,
               {"dpctl ack: expected one alert NAME[:UNIT] or --all"},
               {}});
  v.push_back(
      {"dpctl_ack_unknown", dpctl, "ack flood", 2, {"dpctl: ack: unknown alert 'flood'"}, {}});
  v.push_back({"dpctl_ack_unit_range",
               dpctl,
               "ack thruster_fault:9",
               2,
               {"dpctl: ack: unit \"9\" of thruster_fault is not a thruster number 1..8"},
               {}});
  v.push_back({"dpctl_ack_no_unit",
               dpctl,
               "ack saturation:1",
               2,
               {"dpctl: ack: alert 'saturation' names no unit"},
               {}});
  v.push_back({"dpctl_ack_all_and_name",
               dpctl,
               "ack --all saturation",
               2,
               {"dpctl ack: --all takes no alert name"},
               {}});
  v.push_back({"dpctl_alerts_operand",
               dpctl,
               "alerts x",
               2,
               {"dpctl: alerts: unexpected argument 'x'"},
               {}});
  v.push_back({"dpctl_move_nothing",
               dpctl,
               "move",
               2,
               {"dpctl move: give at least one of --north, --east, --heading"},
               {}});
  v.push_back({"dpctl_move_bad_number",
               dpctl,
               "move --east 5x",
               2,
               {"dpctl move: --east: \"5x\" is not a number"},
               {}});
  v.push_back({"dpctl_move_unknown_option",
               dpctl,
               "move --up 3",
               2,
               {"dpctl move: unknown option --up"},
               {}});
  v.push_back({"dpctl_move_operand",
               dpctl,
               "move --north 3 7",
               2,
               {"dpctl move: unexpected argument '7'"},
               {}});
  v.push_back({"dpctl_valid_move",
               dpctl,
               "--if dpclinone1 --timeout-s 0.2 move --north 10 --east -5 --heading +5",
               1,
               {"dpctl: cannot open dpclinone1"},
               {}});
  v.push_back({"dpctl_help", dpctl, "--help", 0, {}, {"usage: dpctl"}});
  // --version (issue 15): the project version and the commit.
  v.push_back({"dpctl_version", dpctl, "--version", 0, {}, {"dpctl 0.1.0+"}});
  // Negative operands are numbers, not options: parsed, then the bus cannot be opened.
  v.push_back({"dpctl_valid_negative_setpoint",
               dpctl,
               "--if dpclinone1 --timeout-s 0.2 setpoint -5 3.5 -10",
               1,
               {"dpctl: cannot open dpclinone1"},
               {}});
  v.push_back({"dpctl_valid_panel",
               dpctl,
               "--if dpclinone1 panel",
               1,
               {"dpctl: cannot open dpclinone1"},
               {}});
  v.push_back(
      {"dpctl_panel_operand", dpctl, "panel 3", 2, {"dpctl: panel: unexpected argument '3'"}, {}});
  v.push_back({"dpctl_valid_status_follow",
               dpctl,
               "--if dpclinone1 status --follow",
               1,
               {"dpctl: cannot open dpclinone1"},
               {}});

  // Host programs (CLI11, sim_host/tools/host_cli.hpp).
  const std::string player = DP_CLI_DPFW_HIL_PLAYER;
  v.push_back({"player_bad_number",
               player,
               std::string("/dev/null") + " --from-s x",
               2,
               {"dpfw_hil_player: --from-s: \"x\" is not a number"},
               {}});
  v.push_back({"player_unknown_option",
               player,
               std::string("/dev/null") + " --nope",
               2,
               {"dpfw_hil_player: unknown option --nope"},
               {}});
  v.push_back({"player_missing_value",
               player,
               std::string("/dev/null") + " --to-s",
               2,
               {"dpfw_hil_player: missing value for --to-s"},
               {}});
  v.push_back({"player_help", player, "--help", 0, {}, {"dpfw_hil_player", "--from-s"}});
  v.push_back({"player_valid",
               player,
               std::string("/dev/null") + " --from-s 0 --to-s 1 --sensors",
               0,
               {},
               {}});

#ifdef DP_CLI_NMPC_EVAL
  // nmpc-eval and nmpc-tune: usage errors exit 1 (nmpc-eval's 2 means bad rows).
  const std::string eval = DP_CLI_NMPC_EVAL;
  v.push_back({"nmpc_eval_bad_number",
               eval,
               "--T abc",
               1,
               {"nmpc-eval: --T: \"abc\" is not a number"},
               {}});
  v.push_back(
      {"nmpc_eval_unknown_option", eval, "--foo 1", 1, {"nmpc-eval: unknown option --foo"}, {}});
  v.push_back(
      {"nmpc_eval_missing_value", eval, "--T", 1, {"nmpc-eval: missing value for --T"}, {}});
  v.push_back({"nmpc_eval_order",
               eval,
               "--order 5",
               1,
               {"nmpc-eval: --order: \"5\" is out of range (expected 2, 3 or 4)"},
               {}});
  v.push_back({"nmpc_eval_mode",
               eval,
               "--mode fast",
               1,
               {"nmpc-eval: --mode: \"fast\" is not one of paper, constrained"},
               {}});
  v.push_back({"nmpc_eval_help", eval, "--help", 0, {}, {"nmpc-eval", "--lambda1"}});
#endif
#ifdef DP_CLI_NMPC_TUNE
  const std::string tune = DP_CLI_NMPC_TUNE;
  v.push_back({"nmpc_tune_bad_number",
               tune,
               "--T 7.5,x",
               1,
               {"nmpc-tune: --T: \"7.5,x\": \"x\" is not a number"},
               {}});
  v.push_back({"nmpc_tune_bad_range",
               tune,
               "--T 9:0:12",
               1,
               {"nmpc-tune: --T: \"9:0:12\": a range needs step > 0"},
               {}});
  v.push_back(
      {"nmpc_tune_unknown_option", tune, "--bar", 1, {"nmpc-tune: unknown option --bar"}, {}});
  v.push_back({"nmpc_tune_missing_value",
               tune,
               "--lambda1",
               1,
               {"nmpc-tune: missing value for --lambda1"},
               {}});
  v.push_back({"nmpc_tune_help", tune, "--help", 0, {}, {"nmpc-tune", "--scenario"}});
#endif
#ifdef DP_CLI_DP_PLANT
  const std::string plant = DP_CLI_DP_PLANT;
  const std::string plant_sc = src("sim_host/scenarios/paper/environment/condition1.toml");
  v.push_back({"dp_plant_bad_number",
               plant,
               plant_sc + " --duration 12abc",
               2,
               {"dp-plant: --duration: \"12abc\" is not a number"},
               {}});
  v.push_back({"dp_plant_unknown_option",
               plant,
               plant_sc + " --foo",
               2,
               {"dp-plant: unknown option --foo"},
               {}});
  v.push_back({"dp_plant_missing_value",
               plant,
               plant_sc + " -o",
               2,
               {"dp-plant: missing value for -o"},
               {}});
  v.push_back({"dp_plant_duration_range",
               plant,
               plant_sc + " --duration 0",
               2,
               {"dp-plant: --duration: \"0\" is out of range (expected a number > 0)"},
               {}});
  v.push_back({"dp_plant_no_scenario", plant, "", 2, {"dp-plant: SCENARIO is required"}, {}});
  v.push_back({"dp_plant_two_scenarios",
               plant,
               plant_sc + " " + plant_sc,
               2,
               {"dp-plant: unexpected argument"},
               {}});
  v.push_back({"dp_plant_help", plant, "--help", 0, {}, {"dp-plant", "--duration"}});
  v.push_back({"dp_plant_valid", plant, plant_sc + " --duration 1", 0, {}, {"time_s"}});
#endif
#ifdef DP_CLI_DP_SIM
  const std::string sim = DP_CLI_DP_SIM;
  const std::string sim_sc =
      src("sim_host/scenarios/paper/paper_T9_condition1.toml") + " --out " + tmp("sim");
  v.push_back({"dp_sim_bad_number",
               sim,
               sim_sc + " --duration 12abc",
               2,
               {"dp-sim: --duration: \"12abc\" is not a number"},
               {}});
  v.push_back(
      {"dp_sim_unknown_option", sim, sim_sc + " --foo", 2, {"dp-sim: unknown option --foo"}, {}});
  v.push_back({"dp_sim_missing_value",
               sim,
               sim_sc + " --duration",
               2,
               {"dp-sim: missing value for --duration"},
               {}});
  v.push_back({"dp_sim_duration_range",
               sim,
               sim_sc + " --duration -5",
               2,
               {"dp-sim: --duration: \"-5\" is out of range (expected a number > 0)"},
               {}});
  v.push_back({"dp_sim_no_out",
               sim,
               src("sim_host/scenarios/paper/paper_T9_condition1.toml"),
               2,
               {"dp-sim: --out is required"},
               {}});
  v.push_back({"dp_sim_bad_backend",
               sim,
               sim_sc + " --backend gpu",
               2,
               {"dp-sim: --backend: \"gpu\" is not one of dpnode, core"},
               {}});
  v.push_back({"dp_sim_bad_set",
               sim,
               sim_sc + " --set controller.kind",
               2,
               {"dp-sim: --set: \"controller.kind\": expected table.key=VALUE"},
               {}});
  v.push_back({"dp_sim_bad_controller",
               sim,
               sim_sc + " --controller lqr",
               2,
               {"dp-sim: --controller: \"lqr\" is not a controller kind"},
               {}});
  v.push_back({"dp_sim_help", sim, "--help", 0, {}, {"dp-sim", "--duration", "--set"}});
#endif
#ifdef DP_CLI_DP_TUNE
  const std::string dptune = DP_CLI_DP_TUNE;
  const std::string tune_sc =
      "--scenario " + src("sim_host/scenarios/station_keeping/hold_c2_gnss10hz.toml");
  v.push_back({"dp_tune_bad_number",
               dptune,
               tune_sc + " --jobs 2x",
               2,
               {"dp-tune: --jobs: \"2x\" is not an integer"},
               {}});
  v.push_back({"dp_tune_jobs_range",
               dptune,
               tune_sc + " --jobs 0",
               2,
               {"dp-tune: --jobs: \"0\" is out of range (expected 1..64)"},
               {}});
  v.push_back({"dp_tune_unknown_option",
               dptune,
               tune_sc + " --bogus",
               2,
               {"dp-tune: unknown option --bogus"},
               {}});
  v.push_back({"dp_tune_missing_value",
               dptune,
               tune_sc + " --grid",
               2,
               {"dp-tune: missing value for --grid"},
               {}});
  v.push_back({"dp_tune_bad_grid",
               dptune,
               tune_sc + " --grid 'controller.horizon_s=9||12'",
               2,
               {"dp-tune: --grid: \"controller.horizon_s=9||12\": empty value"},
               {}});
  v.push_back({"dp_tune_no_scenario", dptune, "", 2, {"dp-tune: --scenario is required"}, {}});
  v.push_back({"dp_tune_help", dptune, "--help", 0, {}, {"dp-tune", "--grid"}});
#endif
#ifdef DP_CLI_DP_PLANT_NODE
  const std::string node = DP_CLI_DP_PLANT_NODE;
  const std::string node_sc = src("sim_host/scenarios/paper/environment/condition1.toml");
  v.push_back({"dp_plant_node_bad_number",
               node,
               node_sc + " " + kNoBus + " --time-scale abc",
               2,
               {"dp-plant-node: --time-scale: \"abc\" is not a number"},
               {}});
  v.push_back({"dp_plant_node_unknown_option",
               node,
               node_sc + " " + kNoBus + " --what",
               2,
               {"dp-plant-node: unknown option --what"},
               {}});
  v.push_back({"dp_plant_node_missing_value",
               node,
               node_sc + " --sensor-if",
               2,
               {"dp-plant-node: missing value for --sensor-if"},
               {}});
  v.push_back({"dp_plant_node_rate_range",
               node,
               node_sc + " " + kNoBus + " --gnss-rate-hz 0",
               2,
               {"dp-plant-node: --gnss-rate-hz: \"0\" is out of range (expected (0, 100])"},
               {}});
  v.push_back({"dp_plant_node_bad_dropout",
               node,
               node_sc + " " + kNoBus + " --dropout gnss:-1:1:2",
               2,
               {"dp-plant-node: --dropout index: \"-1\" is not an index"},
               {}});
  // --dropout adds faults to the timeline: a sensor the plant lacks is refused like a file's.
  v.push_back({"dp_plant_node_dropout_missing_sensor",
               node,
               node_sc + " " + kNoBus + " --dropout gnss:7:1:2",
               2,
               {"dp-plant-node: dropout[0] gnss8 dropout: the plant has"},
               {}});
  v.push_back({"dp_plant_node_required",
               node,
               node_sc + " --control-if dpclinone1",
               2,
               {"dp-plant-node: --sensor-if is required"},
               {}});
  v.push_back(
      {"dp_plant_node_bad_faults",
       node,
       node_sc + " " + kNoBus + " --faults " + src("sim_host/scenarios/faults/hold_c2_fault.toml"),
       2,
       {"dp-plant-node: --faults: ", "field 'format': expected \"dp-fault-timeline-1\""},
       {}});
  v.push_back({"dp_plant_node_faults_unit",
               node,
               node_sc + " " + kNoBus + " --faults " +
                   src("tests/unit/cli/data/fault_no_such_thruster.toml"),
               2,
               {"fault[0] thruster:no_such_unit trip: the plant has no thruster \"no_such_unit\""},
               {}});
  v.push_back({"dp_plant_node_help", node, "--help", 0, {}, {"dp-plant-node", "--dropout"}});
  v.push_back({"dp_plant_node_valid",
               node,
               node_sc + " " + kNoBus + " --time-scale 2 --duration-s 1 --gnss-rate-hz 5",
               1,
               {"dp-plant-node: --sensor-if: cannot open dpclinone0"},
               {}});
#endif
  return v;
}

class CliErrors : public testing::TestWithParam<Case> {};

TEST_P(CliErrors, ExitStatusAndMessage) {
  const Case& c = GetParam();
  const Result r = run(c);
  EXPECT_EQ(r.status, c.status) << c.args << "\nstderr:\n" << r.err;
  for (const std::string& s : c.err_has) {
    EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in stderr:\n" << r.err;
  }
  for (const std::string& s : c.out_has) {
    EXPECT_NE(r.out.find(s), std::string::npos) << "missing '" << s << "' in stdout:\n" << r.out;
  }
  if (c.status == 0) {
    EXPECT_EQ(r.err, "") << c.args;
  }
}

INSTANTIATE_TEST_SUITE_P(Programs, CliErrors, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
