#!/usr/bin/python3
"""Lists the functions in src/ longer than the limit (80 lines, definition line to closing brace), longest
first, as universal-ctags sees them (lambdas count towards the function around them).

  long_functions.py [--limit N] [--check ALLOWED.txt] [ROOT]

With --check, exits 1 when a function over the limit is not in ALLOWED.txt (one 'path:qualified_name' a line,
'#' comments), or when an allowed one is no longer over the limit (so the list only shrinks).
"""
import argparse
import json
import os
import subprocess
import sys


def long_functions(root, limit):
    out = subprocess.run(['ctags', '--output-format=json', '--fields=+ne', '--kinds-c++=f', '--languages=C++',
                          '-R', '-o', '-', 'src'], cwd=root, check=True, capture_output=True, text=True).stdout
    found = []
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get('_type') != 'tag' or tag['name'].startswith('__anon') or 'end' not in tag:
            continue
        length = tag['end'] - tag['line'] + 1
        if length > limit:
            scope = '::'.join(p for p in tag.get('scope', '').split('::') if p and not p.startswith('__anon'))
            scope = scope[len('torso_tracker::'):] if scope.startswith('torso_tracker::') else \
                ('' if scope == 'torso_tracker' else scope)
            name = (scope + '::' if scope else '') + tag['name']
            found.append((length, tag['path'] + ':' + name, tag['line']))
    return sorted(found, reverse=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('root', nargs='?', default=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
    ap.add_argument('--limit', type=int, default=80)
    ap.add_argument('--check', metavar='ALLOWED.txt')
    args = ap.parse_args()
    found = long_functions(args.root, args.limit)
    for length, key, line in found:
        print('%4d lines  %s (line %d)' % (length, key, line))
    if not args.check:
        return 0
    with open(args.check) as f:
        allowed = {l.split('#')[0].strip() for l in f} - {''}
    keys = {key for _, key, _ in found}
    bad = False
    for key in sorted(keys - allowed):
        print('long_functions: %s is over %d lines: split it' % (key, args.limit), file=sys.stderr)
        bad = True
    for key in sorted(allowed - keys):
        print('long_functions: %s is allowed but no longer over %d lines: remove it from %s'
              % (key, args.limit, args.check), file=sys.stderr)
        bad = True
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main())
