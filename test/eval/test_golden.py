"""The generator's existing output is byte for byte what it was when golden_hashes.json was recorded
(before the part ground truth was added): silhouettes, JSON files, and the bag topics of then."""
import json
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import golden  # noqa: E402


class Golden(unittest.TestCase):
    def test_output_unchanged(self):
        with open(golden.HASHES) as f:
            want = json.load(f)
        self.assertEqual(sorted(want), sorted(s.name for s in golden.specs()))
        for spec in golden.specs():
            got = golden.fingerprint(spec)
            if 'topics' not in got:          # without rosbag only silhouettes and JSON are compared
                want[spec.name].pop('topics', None)
            self.assertEqual(got, want[spec.name], spec.name)


if __name__ == '__main__':
    unittest.main()
