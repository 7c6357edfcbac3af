"""Bad inputs: one line on stderr naming the file (and line, column), status 2."""

import os
import unittest

from eval_testing import EvalTestCase, flight, write_tum

GOOD_GPS = ("timestamp,latitude,longitude,altitude\n"
            "100.0,47.0,8.0,400.0\n"
            "100.5,47.00001,8.0,400.0\n"
            "101.0,47.00002,8.00001,400.5\n")


class InputErrorTest(EvalTestCase):
    def setUp(self):
        super().setUp()
        t, p, q = flight(seconds=2.0)
        write_tum(self.path("est.txt"), t, p, q)

    def write(self, name, text):
        with open(self.path(name), "w", encoding="utf-8") as f:
            f.write(text)
        return self.path(name)

    def gps_error(self, text, message):
        path = self.write("bad.csv", text)
        self.assert_input_error(f"{path}: {message}", "--est", self.path("est.txt"),
                                "--gps", path)

    def test_gps_missing_column(self):
        self.gps_error("timestamp,latitude,longitude\n1,47,8\n",
                       "line 1: no altitude column (alt/altitude/height) among the header's "
                       "columns: timestamp, latitude, longitude")

    def test_gps_no_rows(self):
        self.gps_error("timestamp,latitude,longitude,altitude\n\n# nothing yet\n",
                       "no GPS fixes after the header (line 1)")

    def test_gps_empty_file(self):
        self.gps_error("", "empty file: no header and no GPS fixes")

    def test_gps_non_numeric_value(self):
        self.gps_error(GOOD_GPS + "101.5,47.00003,8.0x,400.5\n",
                       "line 5, column 3 (longitude): '8.0x' is not a number")
        self.gps_error("time lat lon alt\n1 47 8 nan\n",
                       "line 2, column 4 (alt): 'nan' is not a number")

    def test_gps_short_row(self):
        self.gps_error(GOOD_GPS + "102.0,47.0\n", "line 5: expected at least 4 fields, found 2")

    def test_gps_no_header(self):
        self.gps_error("100.0,47.0,8.0,400.0\n",
                       "line 1: no header line naming the columns "
                       "(e.g. 'timestamp,latitude,longitude,altitude')")

    def test_gps_ambiguous_and_out_of_range(self):
        self.gps_error("t,time,lat,lon,alt\n", "line 1: columns 1 and 2 both name the timestamp")
        self.gps_error(GOOD_GPS.replace("47.00001", "91.5"),
                       "line 3, column 2 (latitude): latitude 91.5 is outside [-90, 90]")
        self.gps_error("timestamp [min],lat,lon,alt\n1,47,8,400\n",
                       "line 1: timestamp unit 'min' is not one of s, ms, us, ns")

    def test_gps_timestamps_must_increase(self):
        self.gps_error(GOOD_GPS + "100.5,47.0,8.0,400.0\n",
                       "line 5: timestamp 100.5 is not after the previous fix's (line 4)")

    def test_gps_unreadable(self):
        missing = self.path("missing.csv")
        self.assert_input_error(f"{missing}: cannot open file for reading",
                                "--est", self.path("est.txt"), "--gps", missing)
        self.assert_input_error(f"{self.dir}: is a directory, not a file",
                                "--est", self.path("est.txt"), "--gps", self.dir)

    def tum_error(self, text, message):
        path = self.write("bad.txt", text)
        self.assert_input_error(f"{path}: {message}", "--est", path, "--gt", self.path("est.txt"))

    def test_tum_errors(self):
        self.tum_error("# t x y z qx qy qz qw\n1 2 3 4 0 0 0 1\n1.1 2 3 4 0 0 1\n",
                       "line 3: expected 8 fields (t tx ty tz qx qy qz qw), found 7")
        self.tum_error("1 2 3 4 0 0 0 1\n2 2 y 4 0 0 0 1\n",
                       "line 2, column 3 (ty): 'y' is not a number")
        self.tum_error("1 2 3 4 0 0 0 0\n", "line 1: quaternion (qx qy qz qw) is zero")
        self.tum_error("2 2 3 4 0 0 0 1\n1 2 3 4 0 0 0 1\n",
                       "line 2: timestamp 1 is not after the previous one (line 1)")
        self.tum_error("# only a comment\n",
                       "no poses (expected TUM lines 't tx ty tz qx qy qz qw')")
        missing = self.path("missing.txt")
        self.assert_input_error(f"{missing}: cannot read: No such file or directory",
                                "--est", missing, "--gt", self.path("est.txt"))
        with open(self.path("binary.txt"), "wb") as f:
            f.write(b"\xff\xfe\x00\x81")
        self.assert_input_error(f"{self.path('binary.txt')}: not a text file",
                                "--est", self.path("binary.txt"), "--gt", self.path("est.txt"))

    def test_no_pairs_names_both_time_spans(self):
        t, p, q = flight(seconds=2.0, start_s=5000.0)
        write_tum(self.path("late.txt"), t, p, q)
        self.assert_input_error(
            "no estimate pose pairs with the reference: the estimate spans [5000.000, 5001.967] s, "
            "the reference [100.000, 101.967] s, --max-dt 1 s (different clocks or units?)",
            "--est", self.path("late.txt"), "--gt", self.path("est.txt"))

    def test_bad_rpe_delta(self):
        self.assert_input_error(
            "--rpe 3km: expected a positive number with a unit, frames (e.g. 10f) or "
            "metres (e.g. 5m)",
            "--est", self.path("est.txt"), "--gt", self.path("est.txt"), "--rpe", "3km")

    def test_unwritable_outputs(self):
        out = os.path.join(self.dir, "no", "such", "dir", "r.json")
        self.assert_input_error(f"{out}: cannot write: No such file or directory",
                                "--est", self.path("est.txt"), "--gt", self.path("est.txt"),
                                "--json", out)


if __name__ == "__main__":
    unittest.main()
