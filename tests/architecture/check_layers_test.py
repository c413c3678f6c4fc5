#!/usr/bin/env python3
"""Self-test of tools/check_layers.py: synthetic trees, each with one include or link that
breaks the layer rule (or none), in a temporary folder. The checker must pass the clean
tree and fail each broken one with `file:line: rule:` naming the culprit."""

import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "..", "..", "tools", "check_layers.py")

# A clean miniature of the project: one file per layer, each including what it may.
CLEAN = {
    "engine/core/errors.h": "#pragma once\n#include <string>\n",
    "engine/config/config_node.h": '#include "engine/core/errors.h"\n',
    "engine/physics/world.h": '#include "engine/core/errors.h"\n',
    "engine/sensors/imu.h": '#include "engine/physics/world.h"\n#include "imu_noise.h"\n',
    "engine/sensors/imu_noise.h": "#pragma once\n",
    "engine/estimation/estimator.h": '#include "engine/sensors/imu.h"\n',
    "engine/control/mixer.h": '#include "engine/estimation/estimator.h"\n',
    "engine/sim/metrics.h": '#include "engine/control/mixer.h"\n',
    "vehicles/vehicle_file.h": '#include "engine/config/config_node.h"\n#include "engine/physics/world.h"\n',
    "faults/fault_set.h": '#include "engine/sensors/imu.h"\n',
    "hil/link.h": '#include "faults/fault_set.h"\n#include "engine/control/mixer.h"\n',
    "realtime/pacer.h": '#include "engine/core/errors.h"\n',
    "render/camera.h": '#include "engine/physics/world.h"\n',
    "app/scenario/scenario.h": '#include "hil/link.h"\n#include "vehicles/vehicle_file.h"\n',
    "app/runner.h": '#include "app/scenario/scenario.h"\n#include "render/camera.h"\n',
    "fc/flight_computer.h": '#include "app/scenario/scenario.h"\n#include "hil/link.h"\n',
    "bench/bench.cc": '#include "app/runner.h"\n',
    "tests/runner_test.cc": '#include "app/runner.h"\n#include "fc/flight_computer.h"\n'
                            '#include "tests/test_support.h"\n',
    "tests/test_support.h": "#pragma once\n",
    # A quoted header from outside the tree is not the rule's business.
    "engine/physics/world.cc": '#include "world.h"\n#include "btBulletDynamicsCommon.h"\n',
    "engine/CMakeLists.txt": "add_library(quadsim_engine INTERFACE)\n"
                             "target_link_libraries(quadsim_engine INTERFACE quadsim_sim quadsim_config)\n",
    "engine/core/CMakeLists.txt": "quadsim_engine_library(quadsim_core\n  SOURCES errors.cc\n"
                                  "  PUBLIC Eigen3::Eigen)\n",
    "engine/config/CMakeLists.txt": "quadsim_engine_library(quadsim_config SOURCES c.cc PUBLIC quadsim_core yaml-cpp)\n",
    "engine/physics/CMakeLists.txt": "# links core only\nquadsim_engine_library(quadsim_physics\n"
                                     "  SOURCES world.cc\n  PUBLIC quadsim_core PkgConfig::BULLET)\n",
    "engine/sim/CMakeLists.txt": "quadsim_engine_library(quadsim_sim SOURCES m.cc PUBLIC quadsim_physics)\n",
    "faults/CMakeLists.txt": "add_library(quadsim_faults f.cc)\n"
                             "target_link_libraries(quadsim_faults PUBLIC quadsim_engine PRIVATE w)\n",
    "app/CMakeLists.txt": "add_library(quadsim_app runner.cc)\n"
                          "target_link_libraries(quadsim_app PUBLIC quadsim_faults quadsim_engine)\n",
    "hil/CMakeLists.txt": "add_library(quadsim_hil link.cc)\n"
                          "target_link_libraries(quadsim_hil PUBLIC quadsim_faults quadsim_engine)\n",
    "fc/CMakeLists.txt": "add_executable(quadsim-fc fc.cc)\n"
                         "target_link_libraries(quadsim-fc PRIVATE quadsim_hil)\n",
    # A build folder is not source: what it holds is never read.
    "build/CMakeCache.txt": "",
    "build/generated/bad.h": '#include "app/runner.h"\n',
}


def run(files):
    """(exit code, output) of the checker on a tree of CLEAN with `files` changed."""
    tree = dict(CLEAN)
    tree.update(files)
    with tempfile.TemporaryDirectory(prefix="check_layers_") as root:
        for rel, text in tree.items():
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        p = subprocess.run([sys.executable, CHECKER, root], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr


class CheckLayers(unittest.TestCase):
    def fails_with(self, files, *parts):
        code, out = run(files)
        self.assertEqual(code, 1, out)
        for part in parts:
            self.assertIn(part, out)
        return out

    def test_clean_tree_passes(self):
        code, out = run({})
        self.assertEqual(code, 0, out)
        self.assertIn("every include and link points down", out)

    def test_a_lower_engine_layer_including_a_higher_one_fails(self):
        self.fails_with({"engine/physics/world.h": '#include "engine/core/errors.h"\n'
                                                   '#include "engine/sim/metrics.h"\n'},
                        'engine/physics/world.h:2: rule: engine/physics includes engine/sim '
                        '("engine/sim/metrics.h"); engine/physics may include only engine/core')

    def test_core_includes_nothing_else(self):
        self.fails_with({"engine/core/errors.h": '#include "engine/physics/world.h"\n'},
                        "engine/core/errors.h:1: rule: engine/core includes engine/physics",
                        "engine/core may include nothing outside itself")

    def test_only_the_parsers_see_config(self):
        self.fails_with({"engine/control/mixer.h": '#include "engine/config/config_node.h"\n'},
                        "engine/control/mixer.h:1: rule: engine/control includes engine/config")

    def test_engine_never_includes_the_folders_above_it(self):
        for folder, header in [("vehicles", "vehicle_file.h"), ("faults", "fault_set.h"),
                               ("hil", "link.h"), ("realtime", "pacer.h"),
                               ("render", "camera.h"), ("app", "runner.h"),
                               ("fc", "flight_computer.h")]:
            with self.subTest(folder=folder):
                self.fails_with({"engine/sim/metrics.cc": f'\n#include "{folder}/{header}"\n'},
                                f"engine/sim/metrics.cc:2: rule: engine/sim includes {folder}")

    def test_a_relative_include_is_judged_by_the_file_it_names(self):
        self.fails_with({"engine/physics/world.cc": '#include "../../app/runner.h"\n'},
                        "engine/physics/world.cc:1: rule: engine/physics includes app")

    def test_neighbours_only_as_the_table_says(self):
        self.fails_with({"faults/fault_set.h": '#include "hil/link.h"\n'},
                        "faults/fault_set.h:1: rule: faults includes hil")
        self.fails_with({"render/camera.h": '#include "vehicles/vehicle_file.h"\n'},
                        "render/camera.h:1: rule: render includes vehicles",
                        "render may include only engine/*")

    def test_fc_sees_the_scenario_reader_but_not_the_runner(self):
        self.fails_with({"fc/flight_computer.h": '#include "app/runner.h"\n'},
                        "fc/flight_computer.h:1: rule: fc includes app",
                        "fc may include only engine/*, app/scenario, hil")

    def test_the_scenario_reader_does_not_see_the_runner(self):
        self.fails_with({"app/scenario/scenario.cc": '#include "app/runner.h"\n'},
                        "app/scenario/scenario.cc:1: rule: app/scenario includes app")

    def test_a_folder_without_a_rule_fails(self):
        self.fails_with({"gadgets/thing.cc": '#include "engine/core/errors.h"\n'},
                        "gadgets/thing.cc:1: rule: no layer rule for folder 'gadgets'")

    def test_a_library_linking_a_higher_layer_fails(self):
        self.fails_with({"engine/physics/CMakeLists.txt":
                         "quadsim_engine_library(quadsim_physics\n  SOURCES world.cc\n"
                         "  PUBLIC quadsim_core\n  PRIVATE quadsim_sim)\n"},
                        "engine/physics/CMakeLists.txt:1: rule: engine/physics links quadsim_sim "
                        "of engine/sim")
        self.fails_with({"fc/CMakeLists.txt": "add_executable(quadsim-fc fc.cc)\n\n"
                                              "target_link_libraries(quadsim-fc\n"
                                              "  PRIVATE quadsim_hil quadsim_app)\n"},
                        "fc/CMakeLists.txt:3: rule: fc links quadsim_app of app")
        self.fails_with({"engine/core/CMakeLists.txt":
                         "quadsim_engine_library(quadsim_core SOURCES e.cc PUBLIC quadsim_engine)\n"},
                        "engine/core/CMakeLists.txt:1: rule: engine/core links quadsim_engine of engine")

    def test_every_violation_is_listed(self):
        out = self.fails_with({"engine/core/errors.h": '#include "engine/sim/metrics.h"\n',
                               "hil/link.h": '#include "app/runner.h"\n'},
                              "check_layers: 2 violation(s)")
        self.assertIn("engine/core/errors.h:1:", out)
        self.assertIn("hil/link.h:1:", out)


if __name__ == "__main__":
    unittest.main(verbosity=2)
