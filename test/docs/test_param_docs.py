#!/usr/bin/python3
"""docs/parameters.md and the README parameter section match cfg/TorsoTracker.cfg; the generator reads a
.cfg correctly (types, defaults, ranges, levels, enums) and --check notices stale files."""
import contextlib
import io
import os
import shutil
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, 'scripts'))
import gen_param_docs  # noqa: E402

TINY_CFG = '''#!/usr/bin/python3
PACKAGE = "demo"
from dynamic_reconfigure.parameter_generator_catkin import ParameterGenerator, double_t, int_t, bool_t, str_t
gen = ParameterGenerator()
# level bit 1: restarts the thing
# level bit 2: reallocates buffers
gen.add("rate", double_t, 0, "Rate [Hz]", 2.5, 0.5, 20)
gen.add("size", int_t, 3, "Buffer | size", 4, 1, 64)
gen.add("on", bool_t, 1, "Switch", False)
gen.add("label", str_t, 0, "A label", "abc")
shape = gen.enum([gen.const("Square", int_t, 0, "four sides"), gen.const("Round", int_t, 1, "no corners")], "Shape")
gen.add("shape", int_t, 0, "The shape", 1, 0, 1, edit_method=shape)
extra = gen.add_group("Extra")
extra.add("deep", int_t, 0, "In a group", 7, 0, 9)
exit(gen.generate(PACKAGE, "demo", "Demo"))
'''


def quiet(fn, *args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = fn(*args)
    return rc, out.getvalue(), err.getvalue()


class CommittedDocs(unittest.TestCase):
    def test_docs_parameters_md_and_readme_section_are_up_to_date(self):
        rc, out, err = quiet(gen_param_docs.main, ['--check'])
        self.assertEqual(rc, 0, 'stale parameter docs; run scripts/gen_param_docs.py\n' + out + err)

    def test_every_cfg_parameter_is_in_the_committed_doc(self):
        gen, _ = gen_param_docs.load_cfg(gen_param_docs.DEFAULT_CFG)
        with open(gen_param_docs.DEFAULT_DOC) as f:
            doc = f.read()
        for p in gen.params:
            self.assertIn('| `%s` |' % p['name'], doc)
        self.assertGreaterEqual(len(gen.params), 5)


class ParamTable(unittest.TestCase):
    """scripts/gen_param_table.py: the C++ view of the same table has one row per cfg parameter."""

    def test_header_has_one_row_per_cfg_parameter_with_its_numbers_and_core_field(self):
        import gen_param_table
        tmp = tempfile.mkdtemp(prefix='gen_param_table_')
        try:
            out = os.path.join(tmp, 'TorsoTrackerParams.h')
            self.assertEqual(gen_param_table.main(['x', gen_param_docs.DEFAULT_CFG, out, 'TT_PARAMS']), 0)
            with open(out) as f:
                header = f.read()
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        gen, _ = gen_param_docs.load_cfg(gen_param_docs.DEFAULT_CFG)
        rows = [l.strip() for l in header.splitlines() if l.strip().startswith('X(')]
        self.assertEqual([r[2:].split(',')[0] for r in rows], [p['name'] for p in gen.params])
        self.assertIn('#define TT_PARAMS_RESET_LEVEL 1', header)
        self.assertIn('X(sigma, double, 1, 1.5, 0.0, 10.0, preprocess.sigma)', header)
        self.assertIn('X(use_matching, bool, 0, true, false, true, tracker.use_matching)', header)
        self.assertIn('X(regression, bool, 1, true, false, true, tracker.regression)', header)


class Generator(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='gen_param_docs_')
        self.cfg = os.path.join(self.tmp, 'Demo.cfg')
        with open(self.cfg, 'w') as f:
            f.write(TINY_CFG)
        self.doc = os.path.join(self.tmp, 'parameters.md')
        self.readme = os.path.join(self.tmp, 'README.md')
        with open(self.readme, 'w') as f:
            f.write('# Demo\n\nbefore\n\n%s\nold text\n%s\n\nafter\n' % (gen_param_docs.BEGIN, gen_param_docs.END))

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def args(self, *extra):
        return ['--cfg', self.cfg, '--doc', self.doc, '--readme', self.readme] + list(extra)

    def test_reads_names_types_defaults_ranges_levels_enums_and_groups(self):
        gen, levels = gen_param_docs.load_cfg(self.cfg)
        by_name = {p['name']: p for p in gen.params}
        self.assertEqual([p['name'] for p in gen.params], ['rate', 'size', 'on', 'label', 'shape', 'deep'])
        self.assertEqual((by_name['rate']['type'], by_name['rate']['default'], by_name['rate']['min'],
                          by_name['rate']['max'], by_name['rate']['level']), ('double_t', 2.5, 0.5, 20, 0))
        self.assertEqual(by_name['size']['level'], 3)
        self.assertEqual([c['name'] for c in by_name['shape']['enum']['constants']], ['Square', 'Round'])
        self.assertEqual(by_name['deep']['group'], 'Extra')
        self.assertEqual(levels, {1: 'restarts the thing', 2: 'reallocates buffers'})

    def test_rendered_rows_and_legend(self):
        gen, levels = gen_param_docs.load_cfg(self.cfg)
        doc = gen_param_docs.render_doc(gen, levels, 'cfg/Demo.cfg')
        self.assertIn('| `rate` | double | 2.5 | 0.5 .. 20.0 | 0 | Rate [Hz] |', doc)
        self.assertIn('| `size` | int | 4 | 1 .. 64 | 3 | Buffer \\| size |', doc)
        self.assertIn('| `on` | bool | false |  | 1 | Switch |', doc)
        self.assertIn('| `label` | str | "abc" |  | 0 | A label |', doc)
        self.assertIn('1 = `Round` (no corners)', doc)
        self.assertIn('| 0 | `Square` | four sides |', doc)
        self.assertIn('`3`: restarts the thing; reallocates buffers', doc)

    def test_writes_then_check_passes_and_readme_outside_the_markers_is_kept(self):
        rc, _, err = quiet(gen_param_docs.main, self.args())
        self.assertEqual(rc, 0, err)
        rc, _, err = quiet(gen_param_docs.main, self.args('--check'))
        self.assertEqual(rc, 0, err)
        with open(self.readme) as f:
            readme = f.read()
        self.assertTrue(readme.startswith('# Demo\n\nbefore\n\n' + gen_param_docs.BEGIN))
        self.assertTrue(readme.endswith(gen_param_docs.END + '\n\nafter\n'))
        self.assertNotIn('old text', readme)
        self.assertIn('| `deep` | int | 7 | 0 .. 9 | 0 | In a group |', readme)

    def test_check_fails_after_the_cfg_changes(self):
        self.assertEqual(quiet(gen_param_docs.main, self.args())[0], 0)
        with open(self.cfg, 'w') as f:
            f.write(TINY_CFG.replace('"Rate [Hz]", 2.5', '"Rate [Hz]", 3.5'))
        rc, out, err = quiet(gen_param_docs.main, self.args('--check'))
        self.assertEqual(rc, 1)
        self.assertIn('+| `rate` | double | 3.5 |', out)
        self.assertIn('out of date', err)
        rc, out, err = quiet(gen_param_docs.main, self.args('--check', '--no-readme'))
        self.assertEqual(rc, 1, 'the doc alone is stale too')

    def test_broken_inputs_are_errors(self):
        with open(self.readme, 'w') as f:
            f.write('# no markers\n')
        rc, _, err = quiet(gen_param_docs.main, self.args())
        self.assertEqual(rc, 1)
        self.assertIn('params:begin', err)
        rc, _, err = quiet(gen_param_docs.main, ['--cfg', os.path.join(self.tmp, 'missing.cfg'), '--no-readme'])
        self.assertEqual(rc, 1)
        with open(self.cfg, 'w') as f:
            f.write(TINY_CFG.replace('gen.add("on"', 'gen.add("rate"'))
        rc, _, err = quiet(gen_param_docs.main, self.args())
        self.assertEqual(rc, 1)
        self.assertIn("'rate' is added twice", err)


if __name__ == '__main__':
    unittest.main()
