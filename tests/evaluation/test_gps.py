"""GPS through fw_geodetic (GeographicLib::LocalCartesian): round trips, CSV
variants, the ENU origin and finding the tool."""

import os
import shutil
import unittest

import numpy as np

from eval_testing import (BIN_DIR, ORIGIN, SCRIPTS_DIR, EvalTestCase, flight, read_gps_rows,
                          rotation, transform_poses, write_gps, write_tum)


class GpsTest(EvalTestCase):
    def setUp(self):
        super().setUp()
        # A smooth turn (no flapping bob) so 10 Hz GPS interpolates to < 1 mm.
        self.t, self.p, self.q = flight(seconds=12.0, flap_amplitude_m=0.0)
        est_p, est_q = transform_poses(self.p, self.q, 0.3, rotation([0, 0.3, 1], 2.0),
                                       np.array([5.0, 1.0, -2.0]))
        write_tum(self.path("est.txt"), self.t, est_p, est_q)
        write_gps(self.path("gps.csv"), self.t, self.p)

    def test_round_trip_enu_geodetic_enu_gives_zero_ate(self):
        r = self.evaluate("--est", self.path("est.txt"), "--gps", self.path("gps.csv"))
        self.assertLess(r["ate_m"]["max"], 2e-6)
        self.assertAlmostEqual(r["scale"], 1.0 / 0.3, delta=1e-5)
        self.assertEqual(r["pairs"], len(self.t))
        self.assertEqual(r["reference_kind"], "gps")
        # The default ENU origin is the first fix.
        self.assertTrue(np.allclose(r["gps_origin"][:2], ORIGIN[:2], atol=1e-10))
        self.assertAlmostEqual(r["gps_origin"][2], ORIGIN[2] + self.p[0, 2], delta=1e-6)

    def test_given_origin_reproduces_the_enu_frame_without_alignment(self):
        write_tum(self.path("gt.txt"), self.t, self.p, self.q)
        r = self.evaluate("--est", self.path("gt.txt"), "--gps", self.path("gps.csv"),
                          "--align", "none", "--gps-origin", ",".join(map(str, ORIGIN)))
        self.assertLess(r["ate_m"]["max"], 2e-6)

    def test_ten_hz_gps_is_interpolated(self):
        write_gps(self.path("gps10.csv"), self.t[::3], self.p[::3])
        r = self.evaluate("--est", self.path("est.txt"), "--gps", self.path("gps10.csv"),
                          "--rpe", "5m")
        self.assertLess(r["ate_m"]["max"], 1e-3)
        self.assertEqual(r["pairs"], len(self.t) - 2)  # the last two are past the last fix
        self.assertEqual(r["rpe"]["mode"], "displacement")
        self.assertLess(r["rpe"]["trans_m"]["max"], 2e-3)

    def test_max_dt_drops_poses_in_a_gps_outage(self):
        # 10 Hz GPS with a 3 s outage from 104 s to 107 s: poses more than
        # max_dt from both fixes around them are dropped (89 poses at 30 Hz lie
        # inside it; 16 (36) on each side are within 0.55 s (1.21 s) of a fix);
        # 2 s keeps all.
        fixes = np.flatnonzero(((self.t[::3] <= 104.0) | (self.t[::3] >= 107.0))) * 3
        write_gps(self.path("outage.csv"), self.t[fixes], self.p[fixes])
        gps_t = self.t[fixes]
        inside = self.t <= gps_t[-1]
        nearest = np.abs(self.t[:, None] - gps_t[None, :]).min(axis=1)
        for max_dt, dropped in ((0.55, 89 - 2 * 16), (1.21, 89 - 2 * 36), (2.0, 0)):
            with self.subTest(max_dt=max_dt):
                r = self.evaluate("--est", self.path("est.txt"), "--gps", self.path("outage.csv"),
                                  "--max-dt", str(max_dt))
                self.assertEqual(r["pairs"], int(np.sum(inside & (nearest <= max_dt))))
                self.assertEqual(r["pairs"], int(np.sum(inside)) - dropped)

    def write_variant(self, name, header, separator, columns, nanoseconds=False,
                      line_end="\n", preamble=""):
        """Rewrites gps.csv with another header and column order. `columns`
        lists, per output column, the index into (t, lat, lon, alt) or None for
        an extra column."""
        _, rows = read_gps_rows(self.path("gps.csv"))
        with open(self.path(name), "w", encoding="utf-8", newline="") as f:
            f.write(preamble + header + line_end)
            for row in rows:
                values = list(row)
                if nanoseconds:
                    values[0] = str(int(round(float(values[0]) * 1e9)))
                fields = [values[c] if c is not None else "7" for c in columns]
                f.write(separator.join(fields) + line_end)
        return self.path(name)

    def test_every_csv_variant_gives_the_same_result(self):
        variants = [
            ("a.csv", "timestamp,latitude,longitude,altitude", ",", [0, 1, 2, 3], False),
            ("b.txt", "time lat lon alt", " ", [0, 1, 2, 3], False),
            ("c.csv", "t,lat,lng,height", ",", [0, 1, 2, 3], True),
            ("d.csv", "#timestamp [ns],longitude,latitude,speed,altitude", ",",
             [0, 2, 1, None, 3], True),
            ("e.txt", "Latitude\tLongitude\tHeight\tTime", "\t", [1, 2, 3, 0], True),
        ]
        for name, header, separator, columns, ns in variants:
            with self.subTest(variant=name):
                path = self.write_variant(name, header, separator, columns, ns)
                r = self.evaluate("--est", self.path("est.txt"), "--gps", path)
                self.assertEqual(r["pairs"], len(self.t))
                self.assertLess(r["ate_m"]["max"], 2e-6)
        with self.subTest(variant="spaces after commas, CRLF, comments"):
            path = self.write_variant("f.csv", "Time, Lat, Lon, Alt", ", ", [0, 1, 2, 3],
                                      line_end="\r\n", preamble="# logged by U-Dove\r\n\r\n")
            r = self.evaluate("--est", self.path("est.txt"), "--gps", path)
            self.assertEqual(r["pairs"], len(self.t))
            self.assertLess(r["ate_m"]["max"], 2e-6)

    def test_relative_nanosecond_clock_is_detected(self):
        # Both clocks start at 0; GPS in ns, the estimate in s.
        t0 = self.t[0]
        est_t = self.t - t0
        write_tum(self.path("est0.txt"), est_t, self.p, self.q)
        write_gps(self.path("gps0.csv"), est_t, self.p, nanoseconds=True)
        r = self.evaluate("--est", self.path("est0.txt"), "--gps", self.path("gps0.csv"))
        self.assertEqual(r["pairs"], len(self.t))
        self.assertAlmostEqual(r["reference_span_s"][1], est_t[-1], delta=1e-9)

    def test_tool_found_through_fwslam_bin_dir(self):
        r = self.run_script("--est", self.path("est.txt"), "--gps", self.path("gps.csv"),
                            tool=False, env={"FWSLAM_BIN_DIR": BIN_DIR})
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_tool_not_found(self):
        # A copy of the scripts outside any build tree, no FWSLAM_BIN_DIR.
        copy = self.path("repo/scripts")
        shutil.copytree(SCRIPTS_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
        expected = os.path.join(self.path("repo"), "build", "bin", "fw_geodetic")
        self.assert_input_error(
            f"fw_geodetic not found (tried {expected}): build it with 'cmake --build build "
            f"--target fw_geodetic' or pass --geodetic-tool",
            "--est", self.path("est.txt"), "--gps", self.path("gps.csv"),
            tool=False, script=os.path.join(copy, "evaluate_ate.py"), env={})
        self.assert_input_error(
            "/nonexistent/fw_geodetic: --geodetic-tool is not an executable file",
            "--est", self.path("est.txt"), "--gps", self.path("gps.csv"),
            "--geodetic-tool", "/nonexistent/fw_geodetic", tool=False)


if __name__ == "__main__":
    unittest.main()
