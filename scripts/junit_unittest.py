#!/usr/bin/python3
"""junit_unittest.py XML SUITE TEST_FILE...: runs the unittest cases of the given files and writes JUnit XML.

For test steps outside ctest (mk/*.mk TEST_HOOKS): the summariser counts every case in XML. A file that
cannot be imported is a failed case. Exit status 1 when a case failed or errored.
"""
import importlib.util
import os
import sys
import time
import traceback
import unittest
from xml.sax.saxutils import quoteattr, escape


class Collect(unittest.TextTestResult):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.cases = []  # (classname, name, seconds, kind or None, text)
        self._t0 = 0.0

    def startTest(self, test):
        self._t0 = time.time()
        super().startTest(test)

    def _add(self, test, kind, text=''):
        cls = '%s.%s' % (type(test).__module__, type(test).__name__)
        name = getattr(test, '_testMethodName', str(test))
        self.cases.append((cls, name, time.time() - self._t0, kind, text))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._add(test, None)

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._add(test, 'failure', self._exc_info_to_string(err, test))

    def addError(self, test, err):
        super().addError(test, err)
        self._add(test, 'error', self._exc_info_to_string(err, test))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._add(test, 'skipped', reason)


def main(argv):
    if len(argv) < 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    xml, suite_name, files = argv[1], argv[2], argv[3:]
    suite = unittest.TestSuite()
    broken = []
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        try:
            sys.path.insert(0, os.path.dirname(os.path.abspath(path)))
            spec = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            suite.addTests(unittest.defaultTestLoader.loadTestsFromModule(module))
        except Exception:  # noqa: BLE001 (reported as a failed case)
            broken.append((name, traceback.format_exc()))
    result = unittest.TextTestRunner(resultclass=Collect, verbosity=2).run(suite)
    cases = result.cases + [(n, 'import', 0.0, 'error', t) for n, t in broken]
    failures = sum(1 for c in cases if c[3] == 'failure')
    errors = sum(1 for c in cases if c[3] == 'error')
    os.makedirs(os.path.dirname(os.path.abspath(xml)), exist_ok=True)
    with open(xml, 'w') as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name=%s tests="%d" failures="%d" errors="%d">\n'
                % (quoteattr(suite_name), len(cases), failures, errors))
        for cls, name, sec, kind, text in cases:
            f.write('  <testcase classname=%s name=%s time="%.3f">' % (quoteattr(cls), quoteattr(name), sec))
            if kind in ('failure', 'error'):
                f.write('<%s message=%s>%s</%s>' % (kind, quoteattr(text.strip().splitlines()[-1] if text else kind),
                                                   escape(text), kind))
            elif kind == 'skipped':
                f.write('<skipped message=%s/>' % quoteattr(text))
            f.write('</testcase>\n')
        f.write('</testsuite>\n')
    print('junit_unittest: %d cases, %d failures, %d errors -> %s' % (len(cases), failures, errors, xml))
    return 1 if failures or errors or not cases else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
