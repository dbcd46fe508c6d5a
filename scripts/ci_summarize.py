#!/usr/bin/python3
"""Counts real test cases in the JUnit XML under a catkin test_results folder.

ctest counts test files and `catkin_make run_tests` exits 0 on failures; catkin_test_results counts gtest
files and rostests twice. This reads every <testcase> once:
  * gtest-*.xml and rosunit-*.xml hold the cases;
  * rostest-*.xml is rostest's wrapper around a rosunit file: counted only when it failed (a test node
    that crashed or timed out writes no rosunit file);
  * MISSING-*.xml (written by catkin when a test produced no result) counts as failures.
Prints the failed cases, `N skipped` when any were skipped, then `N passed, N failed` as the last line. Exit status 1 when anything failed or nothing passed.
"""
import os
import sys
import xml.etree.ElementTree as ET


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return [('%s (unreadable: %s)' % (os.path.basename(path), e), 'failed')]
    out = []
    for tc in root.iter('testcase'):
        name = '%s.%s' % (tc.get('classname', ''), tc.get('name', ''))
        if tc.find('failure') is not None or tc.find('error') is not None:
            out.append((name, 'failed'))
        elif tc.find('skipped') is not None or tc.get('status') == 'notrun' or tc.get('result') == 'skipped':
            out.append((name, 'skipped'))
        else:
            out.append((name, 'passed'))
    if not out:
        # A suite element without cases but with a failure count: treat as one failure.
        failures = sum(int(s.get('failures', 0) or 0) + int(s.get('errors', 0) or 0)
                       for s in root.iter() if s.tag in ('testsuite', 'testsuites'))
        if failures:
            out.append((os.path.basename(path), 'failed'))
    return out


def main(argv):
    base = argv[1] if len(argv) > 1 else 'build/test_results'
    if not os.path.isdir(base):
        print('ci_summarize: no results folder %s' % base)
        print('0 passed, 0 failed')
        return 1
    counts = {'passed': 0, 'failed': 0, 'skipped': 0}
    failed = []
    for dirpath, _, files in sorted(os.walk(base)):
        for f in sorted(files):
            if not f.endswith('.xml'):
                continue
            path = os.path.join(dirpath, f)
            results = cases(path)
            if f.startswith('rostest-'):
                # Only the wrapper's own failure (e.g. "test [x] did not generate test results") counts.
                # Its case for <test test-name="x"> is "...testx"; x's own cases are in rosunit-x.xml.
                kept = []
                for name, status in results:
                    if status != 'failed':
                        continue
                    test_name = name.rsplit('.', 1)[-1]
                    test_name = test_name[4:] if test_name.startswith('test') else test_name
                    rosunit = os.path.join(dirpath, 'rosunit-%s.xml' % test_name)
                    if os.path.exists(rosunit) and any(s == 'failed' for _, s in cases(rosunit)):
                        continue  # already counted from the rosunit file
                    kept.append((name, status))
                results = kept
            elif f.startswith('MISSING-'):
                results = [(f, 'failed')]
            for name, status in results:
                counts[status] += 1
                if status == 'failed':
                    failed.append('%s: %s' % (os.path.relpath(path, base), name))
    for line in failed:
        print('FAILED: %s' % line)
    if counts['skipped']:
        print('%d skipped' % counts['skipped'])
    print('%d passed, %d failed' % (counts['passed'], counts['failed']))
    return 1 if counts['failed'] or counts['passed'] == 0 else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
