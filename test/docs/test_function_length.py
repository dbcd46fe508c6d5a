"""Functions in src/ stay within 80 lines (CONTRIBUTING: short functions), but for the listed known ones."""
import os
import subprocess
import sys
import unittest

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..')


class FunctionLength(unittest.TestCase):
    def test_no_function_in_src_over_80_lines_except_the_listed_ones(self):
        r = subprocess.run([sys.executable, os.path.join(REPO, 'scripts', 'long_functions.py'), '--check',
                            os.path.join(REPO, 'scripts', 'long_functions_allowed.txt'), REPO],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)


if __name__ == '__main__':
    unittest.main()
