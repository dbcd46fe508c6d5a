#!/usr/bin/python3
"""Generates the parameter reference of torso_tracker from cfg/TorsoTracker.cfg, so it cannot drift:
docs/parameters.md, the README section and config/default.yaml (the launch files' defaults).

The .cfg is run as it is, against a small stand-in for dynamic_reconfigure's ParameterGenerator that
records every gen.add / gen.enum / gen.const / gen.add_group call (no files are generated, no ROS is
needed). Comment lines of the form `# level bit N: meaning` in the .cfg explain the level column.

  gen_param_docs.py                 write docs/parameters.md, the README section and config/default.yaml
  gen_param_docs.py --check         exit 1 (and show a diff) when either is out of date
  gen_param_docs.py --stdout        print the generated docs/parameters.md

The README section lies between the lines `<!-- params:begin -->` and `<!-- params:end -->`.
"""
import argparse
import difflib
import os
import re
import runpy
import sys
import types

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CFG = os.path.join(REPO, 'cfg', 'TorsoTracker.cfg')
DEFAULT_DOC = os.path.join(REPO, 'docs', 'parameters.md')
DEFAULT_README = os.path.join(REPO, 'README.md')
DEFAULT_YAML = os.path.join(REPO, 'config', 'default.yaml')
# Keys of config/default.yaml that only the nodelet reads (not in the .cfg).
ROS_LAYER_YAML = ['# ROS layer (read once at start):', 'queue_size: 1', 'lazy: true']
# The other parameter tables with a page of their own: cfg -> (page, node name, what the parameters are,
# changeable at run time).
OTHER_PAGES = {
    os.path.join(REPO, 'cfg', 'DepthSilhouette.cfg'): (
        os.path.join(REPO, 'docs', 'depth_parameters.md'), '/depth_silhouette',
        'the depth front end `torso_tracker/depth_silhouette` (depth image -> silhouette; also `track_bag '
        '--depth-topic`, which runs it with these defaults)', True),
    os.path.join(REPO, 'cfg', 'TorsoPosition.cfg'): (
        os.path.join(REPO, 'docs', 'torso_position_parameters.md'), '/torso_position',
        'the torso in 3-D `torso_tracker/torso_position` (also `track_bag --depth-topic`, with these defaults)',
        False),
}
BEGIN = '<!-- params:begin -->'
END = '<!-- params:end -->'

TYPES = ('int_t', 'double_t', 'str_t', 'bool_t')


class CfgError(Exception):
    pass


class _Group(object):
    def __init__(self, gen, name):
        self.gen = gen
        self.name = name

    def add(self, name, paramtype, level, description, default=None, min=None, max=None, edit_method=''):
        if paramtype not in TYPES:
            raise CfgError("parameter '%s': unknown type %r" % (name, paramtype))
        if any(p['name'] == name for p in self.gen.params):
            raise CfgError("parameter '%s' is added twice" % name)
        self.gen.params.append({
            'name': name, 'type': paramtype, 'level': level, 'description': description,
            'default': default, 'min': min, 'max': max,
            'enum': self.gen.enums.get(edit_method) if edit_method else None,
            'group': self.name})

    def add_group(self, name, type='', state=True):  # noqa: A002 (the generator's own keyword)
        return _Group(self.gen, name)


class StubGenerator(_Group):
    """Records what the real ParameterGenerator would be given."""

    def __init__(self):
        self.params = []
        self.enums = {}
        self.generated = None
        _Group.__init__(self, self, 'Default')

    def const(self, name, paramtype, value, descr):
        return {'name': name, 'type': paramtype, 'value': value, 'description': descr}

    def enum(self, constants, description):
        # The real generator returns the repr of a dict that is handed back through edit_method=.
        key = '__enum_%d__' % len(self.enums)
        self.enums[key] = {'constants': list(constants), 'description': description}
        return key

    def generate(self, pkgname, nodename, name):
        self.generated = (pkgname, nodename, name)
        return 0


def load_cfg(path):
    """Runs the .cfg against the stand-in generator; returns (generator, level meanings)."""
    if not os.path.isfile(path):
        raise CfgError('cannot read %s' % path)
    stub_gen = StubGenerator()
    module = types.ModuleType('dynamic_reconfigure.parameter_generator_catkin')
    module.ParameterGenerator = lambda: stub_gen
    for t in TYPES:
        setattr(module, t, t)
    package = types.ModuleType('dynamic_reconfigure')
    package.parameter_generator_catkin = module
    saved = {k: sys.modules.get(k) for k in ('dynamic_reconfigure', module.__name__)}
    sys.modules['dynamic_reconfigure'] = package
    sys.modules[module.__name__] = module
    saved_argv = sys.argv
    sys.argv = [path]
    try:
        runpy.run_path(path, run_name='__main__')
    except SystemExit as e:
        if e.code not in (0, None):
            raise CfgError('%s exited with %r' % (path, e.code))
    finally:
        sys.argv = saved_argv
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    if stub_gen.generated is None:
        raise CfgError('%s never called gen.generate()' % path)
    if not stub_gen.params:
        raise CfgError('%s adds no parameters' % path)
    levels = {}
    with open(path) as f:
        for line in f:
            m = re.match(r'\s*#\s*level bit (\d+)\s*:\s*(.+?)\s*$', line)
            if m:
                levels[int(m.group(1))] = m.group(2).rstrip('.')
    return stub_gen, levels


def fmt_value(value, paramtype):
    if value is None:
        return ''
    if paramtype == 'bool_t':
        return 'true' if value else 'false'
    if paramtype == 'double_t':
        return repr(float(value))
    if paramtype == 'str_t':
        return '"%s"' % value
    return str(value)


def fmt_range(p):
    if p['type'] in ('bool_t', 'str_t'):
        return ''
    if p['min'] is None and p['max'] is None:
        return ''
    return '%s .. %s' % (fmt_value(p['min'], p['type']), fmt_value(p['max'], p['type']))


def cell(text):
    return str(text).replace('|', '\\|').replace('\n', ' ')


def describe(p):
    text = p['description']
    if p['enum']:
        consts = ', '.join('%s = `%s` (%s)' % (c['value'], c['name'], c['description'])
                           for c in p['enum']['constants'])
        text += '. Values: ' + consts
    return cell(text)


def table(gen):
    lines = ['| Name | Type | Default | Range | Level | Description |',
             '|---|---|---|---|---|---|']
    for p in gen.params:
        lines.append('| `%s` | %s | %s | %s | %s | %s |' % (
            p['name'], p['type'][:-2], fmt_value(p['default'], p['type']), fmt_range(p), p['level'], describe(p)))
    return lines


def level_legend(gen, levels):
    used = sorted({p['level'] for p in gen.params})
    out = []
    for level in used:
        if level == 0:
            out.append('`0`: applied from the next frame, the tracker keeps its state')
            continue
        meanings = []
        for bit in range(1, 33):
            if level & (1 << (bit - 1)):
                meanings.append(levels.get(bit, 'level bit %d (no `# level bit %d:` comment in the .cfg)' % (bit, bit)))
        out.append('`%d`: %s' % (level, '; '.join(meanings)))
    return 'Level: ' + '; '.join(out) + '.'


def render_other_doc(gen, levels, cfg_rel, node, what, runtime):
    lines = ['# torso_tracker parameters: %s' % cfg_rel, '',
             '<!-- Generated by scripts/gen_param_docs.py from %s; do not edit by hand. -->' % cfg_rel, '',
             'Every parameter of `%s`: private parameters of %s, %s.' % (
                 cfg_rel, what, 'changeable at run time with dynamic_reconfigure' if runtime else
                 'read once at the start (a launch file or rosparam)'), '',
             '```sh',
             ('rosrun dynamic_reconfigure dynparam set %s %s %s' if runtime else 'rosparam set %s/%s %s') % (
                 node, gen.params[0]['name'], fmt_value(gen.params[0]['default'], gen.params[0]['type'])),
             '```', '']
    lines += table(gen)
    lines += ['', level_legend(gen, levels) if runtime else 'Level: unused (no run-time changes).', '',
              'Regenerate with `scripts/gen_param_docs.py` after editing the .cfg (how to add a parameter: the '
              'comment at the top of `%s`); `make test` fails while this file is out of date.' % cfg_rel, '']
    return '\n'.join(lines)


def render_doc(gen, levels, cfg_rel):
    lines = ['# torso_tracker parameters', '',
             '<!-- Generated by scripts/gen_param_docs.py from %s; do not edit by hand. -->' % cfg_rel, '',
             'Every parameter of `%s`: private parameters of the nodelet and the node (defaults also in '
             '`config/default.yaml`), changeable at run time with dynamic_reconfigure, and the keys of '
             '`track_bag --params`.' % cfg_rel, '',
             '```sh',
             'rosrun dynamic_reconfigure dynparam set /torso_tracker %s %s' % (
                 gen.params[0]['name'], fmt_value(gen.params[0]['default'], gen.params[0]['type'])),
             '```', '']
    lines += table(gen)
    lines += ['', level_legend(gen, levels), '']
    enums = [p for p in gen.params if p['enum']]
    if enums:
        lines += ['## Enumerations', '']
        for p in enums:
            lines += ['### `%s`: %s' % (p['name'], p['enum']['description']), '',
                      '| Value | Name | Meaning |', '|---|---|---|']
            for c in p['enum']['constants']:
                lines.append('| %s | `%s` | %s |' % (c['value'], c['name'], cell(c['description'])))
            lines.append('')
    lines += ['Regenerate with `scripts/gen_param_docs.py` after editing the .cfg; '
              '`make test` fails while this file is out of date.', '',
              '## Adding a parameter', '',
              '1. Add the field with its default to the core struct (`include/torso_tracker/*.hpp`).',
              '2. Add one row to the `PARAMS` table of `%s`: name, type, level (`RESET` when a change makes '
              'the back window meaningless: the tracker is reset; else 0), default, min, max, the core field '
              '(of `PipelineParams`) and the description. The dynamic_reconfigure config, the mapping both ways, '
              'the range checks (every YAML, launch-file and reconfigure value), the reset rule and these docs '
              'follow from the row.' % cfg_rel,
              '3. Run `scripts/gen_param_docs.py` (this file, the README table, `config/default.yaml`).', '',
              'Values that break a rule: a parameter file (`track_bag --params`) is refused as a whole, every bad '
              'entry named (exit 2). At the start of the nodelet each bad value of the parameter server (a launch '
              'file, rosparam) is rejected alone with an error naming key, value and range, the others are '
              'applied, and the parameter server is set to what runs. A dynamic_reconfigure value outside the range '
              'is clamped by the server; a value that is not finite, or breaks a rule between parameters '
              '(`torso_top` < `torso_bottom`), is set back to the value in effect with an error, so '
              '`dynparam get` reports what runs.', '']
    return '\n'.join(lines)


def render_readme_section(gen, levels, cfg_rel):
    lines = [BEGIN,
             '<!-- Generated by scripts/gen_param_docs.py from %s; edit the .cfg, then run the script. -->' % cfg_rel,
             '']
    lines += table(gen)
    lines += ['', level_legend(gen, levels) + ' Enumerations and more: [docs/parameters.md](docs/parameters.md).',
              END]
    return '\n'.join(lines)


def yaml_value(p):
    v = p['default']
    if p['type'] == 'bool_t':
        return 'true' if v else 'false'
    if p['type'] == 'double_t':
        return repr(float(v))
    if p['type'] == 'str_t':
        return '"%s"' % v
    return str(v)


def render_yaml(gen, cfg_rel):
    lines = ['# Default parameters of the torso_tracker nodelet (rosparam load; track_bag --params).',
             '# Generated by scripts/gen_param_docs.py from %s; edit the .cfg, then run the script.' % cfg_rel]
    for p in gen.params:
        line = '%s: %s' % (p['name'], yaml_value(p))
        if p['enum']:
            line += '  # ' + ', '.join('%s %s' % (c['value'], c['name']) for c in p['enum']['constants'])
        lines.append(line)
    return '\n'.join(lines + ROS_LAYER_YAML) + '\n'


def replace_section(readme_text, section):
    begin = readme_text.find(BEGIN)
    end = readme_text.find(END)
    if begin < 0 or end < 0 or end < begin:
        raise CfgError('README has no %s ... %s section' % (BEGIN, END))
    if readme_text.find(BEGIN, begin + 1) >= 0:
        raise CfgError('README has more than one %s' % BEGIN)
    return readme_text[:begin] + section + readme_text[end + len(END):]


def main(argv=None):
    ap = argparse.ArgumentParser(
        description='Writes docs/parameters.md and the README parameter section from the dynamic_reconfigure '
                    '.cfg (run against a stand-in generator; no ROS needed).',
        epilog='Exit status: 0 written or up to date, 1 out of date (--check) or a broken .cfg/README.')
    ap.add_argument('--cfg', default=DEFAULT_CFG, help='the .cfg (default: cfg/TorsoTracker.cfg)')
    ap.add_argument('--doc', default=DEFAULT_DOC, help='markdown file to write (default: docs/parameters.md)')
    ap.add_argument('--readme', default=DEFAULT_README,
                    help='README whose params:begin/end section is rewritten (default: README.md)')
    ap.add_argument('--no-readme', action='store_true', help='leave the README alone')
    ap.add_argument('--yaml', default=None,
                    help='defaults file to write (default: config/default.yaml for the default .cfg, else none)')
    ap.add_argument('--check', action='store_true', help='write nothing; exit 1 with a diff when out of date')
    ap.add_argument('--stdout', action='store_true', help='print the generated document and exit')
    args = ap.parse_args(argv)

    try:
        gen, levels = load_cfg(args.cfg)
        cfg_rel = os.path.relpath(os.path.abspath(args.cfg), REPO) if os.path.abspath(args.cfg).startswith(REPO) \
            else os.path.basename(args.cfg)
        doc = render_doc(gen, levels, cfg_rel)
        if args.stdout:
            sys.stdout.write(doc)
            return 0
        wanted = [(args.doc, doc)]
        if not args.no_readme:
            with open(args.readme) as f:
                old_readme = f.read()
            wanted.append((args.readme, replace_section(old_readme, render_readme_section(gen, levels, cfg_rel))))
        yaml_path = args.yaml or (DEFAULT_YAML if os.path.abspath(args.cfg) == DEFAULT_CFG else None)
        if yaml_path:
            wanted.append((yaml_path, render_yaml(gen, cfg_rel)))
        if os.path.abspath(args.cfg) == DEFAULT_CFG and args.doc == DEFAULT_DOC:  # the defaults: every page
            for cfg, (page, node, what, runtime) in OTHER_PAGES.items():
                other, other_levels = load_cfg(cfg)
                wanted.append((page, render_other_doc(other, other_levels, os.path.relpath(cfg, REPO), node, what,
                                                      runtime)))
    except (CfgError, OSError) as e:
        print('gen_param_docs: error: %s' % e, file=sys.stderr)
        return 1

    stale = []
    for path, text in wanted:
        old = open(path).read() if os.path.exists(path) else ''
        if old == text:
            continue
        stale.append(path)
        if args.check:
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                                       path + ' (committed)', path + ' (from the .cfg)'))
        else:
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with open(path, 'w') as f:
                f.write(text)
            print('gen_param_docs: wrote %s (%d parameters)' % (path, len(gen.params)))
    if args.check and stale:
        print('gen_param_docs: out of date: %s; run scripts/gen_param_docs.py' % ', '.join(stale), file=sys.stderr)
        return 1
    if not stale:
        print('gen_param_docs: up to date (%d parameters)' % len(gen.params))
    return 0


if __name__ == '__main__':
    sys.exit(main())
