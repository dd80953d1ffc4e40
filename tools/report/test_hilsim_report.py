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

    def test_camera_logs_give_l_image_t_image_and_the_trend_figure(self):
        with tempfile.TemporaryDirectory() as d:
            runs = []
            for w, h, render_ms in ((320, 240, 16), (640, 480, 22)):
                run = os.path.join(d, f"cam{w}")
                os.makedirs(run)
                rows = [[k, k * 4000, k * 4_000_000, 0, 1000, k * 4_000_000 + 50_000, 0] for k in range(100)]
                write(os.path.join(run, "core_v.csv"), ["k", "sim_time_us", "t_act_rx_ns", "t_step_start_ns",
                                                        "t_step_end_ns", "t_sns_tx_ns", "world_ns"], rows)
                write(os.path.join(run, "impacts_v.csv"),
                      ["sim_time_us", "obstacle", "approach_m_s", "l_impact_sim_ns", "l_impact_wall_ns"],
                      [[24940000, "wall_east", 4.5, 4000000, 4000000]])
                # 15 Hz; the frame is published render_ms + 1 ms after its step
                frames = []
                for k in range(40):
                    step = 1_000_000_000 + k * 66_666_667
                    frames.append([k + 1, k * 66667, w, h, step, step + 500_000, step + render_ms * 1_000_000,
                                   step + (render_ms + 1) * 1_000_000])
                write(os.path.join(run, "camera_v_down.csv"),
                      ["frame_id", "sim_time_us", "width", "height", "t_step_ns", "t_render_start_ns",
                       "t_render_end_ns", "t_published_ns"], frames)
                runs.append(run)
            r = rep.analyse_run(runs[1], 10)
            self.assertEqual(len(r["cameras"]), 1)
            cam = r["cameras"][0]
            self.assertEqual(cam["size"], (640, 480))
            self.assertEqual(len(cam["L_image"]), 35)  # the first five frames are the renderer's warm-up
            self.assertAlmostEqual(cam["L_image"][0], 23000.0)
            self.assertAlmostEqual(cam["T_image"][0], 66666.667, places=2)
            self.assertAlmostEqual(cam["render"][0], 21500.0)
            out = subprocess.run([sys.executable, os.path.join(HERE, "hilsim_report.py")] + runs +
                                 ["--out", d, "--warmup", "10"], capture_output=True, text=True, check=True).stdout
            self.assertIn("L_image 320x240 (v_down) [cam320] | 17.0000 |", out)
            self.assertIn("L_image 640x480 (v_down) [cam640] | 23.0000 |", out)
            try:
                import matplotlib  # noqa: F401
            except ImportError:
                return
            for fig in ("limage_camera.png", "timage_camera.png", "camera_trend.png"):
                self.assertGreater(os.path.getsize(os.path.join(d, fig)), 1000, fig)

    def test_bad_csv_names_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            write(os.path.join(d, "core_a.csv"), ["k", "t_sns_tx_ns"], [[0, "oops"]])
            with self.assertRaises(SystemExit) as cm:
                rep.analyse_run(d, 0)
            self.assertIn("core_a.csv:2", str(cm.exception))

    def test_a_last_line_cut_short_is_left_out(self):
        # a killed run: the core streamed its log and died mid-line
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "core_a.csv")
            with open(p, "w") as f:
                f.write("k,t_sns_tx_ns\n0,1000\n1,2000\n2,30")
            cols = rep.read_csv(p)
            self.assertEqual(cols["k"], [0, 1])
            self.assertEqual(cols["t_sns_tx_ns"], [1000, 2000])


if __name__ == "__main__":
    unittest.main()
