"""The sdof section: the issue's figures computed from the named cases (ratios within the run,
met or not), and the sharp picture put first in each scene's strip."""
import os
import tempfile
import unittest

from fcv_report.load import find_record
from fcv_report.sections import generic, sdof


def rec(case, variant, ms):
    return {"case": case, "variant": variant, "time_ms": {"median": ms}, "error": None}


class Targets(unittest.TestCase):
    def test_ratios_and_verdicts(self):
        records = [rec("blur-1024-b4@1t", "running-sums", 10.0), rec("blur-1024-b64@1t", "running-sums", 11.0),
                   rec("peers-1024-b5@1t", "running-sums", 13.0), rec("peers-1024-b5@1t", "opencv-box", 10.0),
                   rec("peers-512-b31@1t", "running-sums", 2.0), rec("peers-512-b31@1t", "oiio-box-2d", 150.0),
                   rec("frame-20-objects", "running-sums", 25.0)]
        rows = {(r[0], r[1]): r for r in sdof.target_rows(records)}
        b64 = rows[("running-sums: time(b = 64) / time(b = 4), 1024² RGBA", "1 thread")]
        self.assertIn("= 1.10", b64[3])
        self.assertEqual(b64[4], "yes")                      # 1.1 <= 1.2
        cv = rows[("one blur (b = 5) against OpenCV boxFilter", "1 thread")]
        self.assertIn("= 1.30", cv[3])
        self.assertEqual(cv[4], "**no**")                    # 1.3 > 1.2
        oiio = rows[("one blur (b = 31, 512²) against OIIO's 2D convolve", "1 thread")]
        self.assertEqual(oiio[4], "yes")                     # 75x >= 50x
        frame = rows[("a whole frame: 20 objects, 8 distinct b, 1024²", "the run's")]
        self.assertEqual(frame[4], "**no**")                 # 25 ms > 20 ms
        # figures whose cases did not run are dashes, not verdicts
        self.assertEqual(rows[("one blur (b = 63) against OpenCV boxFilter", "all threads")][4], "–")

    def test_failed_records_are_not_used(self):
        r = rec("frame-20-objects", "running-sums", 5.0)
        r["failed"] = True
        self.assertIsNone(find_record([r], "frame-20-objects", "running-sums", None))


class SharpFirst(unittest.TestCase):
    def test_saved_picture_only_when_the_file_exists(self):
        folder = tempfile.mkdtemp()
        os.makedirs(os.path.join(folder, "chess-sharp"))
        open(os.path.join(folder, "chess-sharp", "reference.png"), "wb").close()

        class Ctx:
            images_dir = folder
        self.assertEqual(generic.saved_picture(Ctx, "chess-sharp", "reference"), "images/chess-sharp/reference.png")
        self.assertIsNone(generic.saved_picture(Ctx, "chess-sharp", "running-sums"))


if __name__ == "__main__":
    unittest.main()
