"""Tests for hilsim_report: known inputs give known statistics and figures."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import hilsim_report as rep  # noqa: E402


def write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


class ReportTest(unittest.TestCase):
    def test_summary_values(self):
        s = rep.summarize([1, 2, 3, 4, 100])
        self.assertEqual(s["p50"], 3)
        self.assertEqual(s["max"], 100)
        self.assertAlmostEqual(s["mean"], 22.0)

    def test_board_latency_uses_next_sensor(self):
        # sensor every 4 ms; actuator sent 1 ms after each sensor; next sensor 3 ms later
        sns = [k * 4_000_000 for k in range(10)]
        cs = [t + 1_000_000 for t in sns]
        lat, t = rep.board_measures({"t_sns_ns": sns, "t_cs_ns": cs, "t_c_ns": cs})
        self.assertEqual(len(lat), 9)
        self.assertTrue(all(abs(x - 3000.0) < 1e-9 for x in lat))
        self.assertTrue(all(abs(x - 4000.0) < 1e-9 for x in t))

    def test_end_to_end_writes_table_and_pngs(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "run3")
            os.makedirs(run)
            for v in range(3):
                rows = []
                for k in range(200):
                    t = k * 4_000_000
                    rows.append([k, k * 4000, t, t + 1000, t + 3000, t + 50_000 + v])
                write(os.path.join(run, f"core_v{v}.csv"),
                      ["k", "sim_time_us", "t_act_rx_ns", "t_step_start_ns", "t_step_end_ns", "t_sns_tx_ns"], rows)
            out = subprocess.run([sys.executable, os.path.join(HERE, "hilsim_report.py"), run, "--warmup", "10"],
                                 capture_output=True, text=True, check=True).stdout
            self.assertIn("| 3 | core response |", out)
            self.assertIn("| 3 | step compute | 0.0020 |", out)
            with open(os.path.join(run, "summary.csv")) as f:
                self.assertIn("T_sns (core)", f.read())
            try:
                import matplotlib  # noqa: F401
                have_mpl = True
            except ImportError:
                have_mpl = False
            if have_mpl:
                self.assertIn("figure:", out)
                self.assertGreater(os.path.getsize(os.path.join(run, "latency_core.png")), 1000)

    def test_world_timing_from_world_ns_and_impacts(self):
        with tempfile.TemporaryDirectory() as d:
            rows = [[k, k * 4000, k * 4_000_000, 0, 1000, k * 4_000_000 + 50_000, 2500 + k] for k in range(100)]
            write(os.path.join(d, "core_v.csv"), ["k", "sim_time_us", "t_act_rx_ns", "t_step_start_ns",
                                                  "t_step_end_ns", "t_sns_tx_ns", "world_ns"], rows)
            write(os.path.join(d, "impacts_v.csv"),
                  ["sim_time_us", "obstacle", "approach_m_s", "l_impact_sim_ns", "l_impact_wall_ns"],
                  [[24940000, "wall_east", 4.51, 4000000, 3944600]])
            r = rep.analyse_run(d, 10)
            self.assertEqual(len(r["T_se"]), 90)
            self.assertAlmostEqual(r["T_se"][0], 2.51)
            self.assertEqual(r["L_impact_sim"], [4000.0])
            self.assertAlmostEqual(r["L_impact_wall"][0], 3944.6)

    def test_bad_csv_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "core_a.csv"), ["k", "t_sns_tx_ns"], [[0, "oops"]])
            with self.assertRaises(SystemExit) as cm:
                rep.analyse_run(d, 0)
            self.assertIn("core_a.csv:2", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
