#!/usr/bin/python3
"""Lists the functions of src/, fluid/ and bodies/ longer than a limit (default 120 lines), and exits 1
if there is one: the project's rule that a function reads at once (issue 34).

A function is a brace block opened outside any other (namespaces aside) whose header has a parameter
list and is not a struct, class, enum or union. Comments and string literals are blanked first.
"""
import argparse
import glob
import re
import sys


def blank(text):
    text = re.sub(r'/\*.*?\*/', lambda m: re.sub(r'[^\n]', ' ', m.group(0)), text, flags=re.S)
    text = re.sub(r'//[^\n]*', '', text)
    text = re.sub(r'R"\((.*?)\)"', lambda m: '""' + '\n' * m.group(0).count('\n'), text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    return re.sub(r"'(\\.|[^'\\\n])'", "''", text)


def long_functions(path, limit):
    code = blank(open(path, encoding='utf-8').read())
    found, depth, header, start, line = [], 0, '', None, 1
    for ch in code:
        if ch == '\n':
            line += 1
        if ch == '{':
            if depth == 0 and re.search(r'\bnamespace\b[\w:\s]*$', header):
                header = ''
                continue
            if depth == 0:
                start, opened_by = line, header
            depth += 1
        elif ch == '}':
            if depth == 0:  # a namespace's end
                header = ''
                continue
            depth -= 1
            if depth == 0:
                h = ' '.join(opened_by.split())
                is_type = re.match(r'^(template\s*<.*>\s*)?(struct|class|enum|union)\b', h)
                if '(' in h and not is_type and line - start + 1 > limit:
                    found.append((line - start + 1, path, start, h[-90:]))
                header = ''
        elif depth == 0:
            header = '' if ch == ';' else header + ch
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--limit', type=int, default=120)
    parser.add_argument('--root', default='.')
    args = parser.parse_args()
    files = sorted(f for d in ('src', 'fluid', 'bodies') for f in glob.glob(f'{args.root}/{d}/**/*.[ch]pp', recursive=True))
    found = [f for path in files for f in long_functions(path, args.limit)]
    for n, path, start, header in sorted(found, reverse=True):
        print(f'{path}:{start}: {n} lines: {header}')
    print(f'{len(files)} files, {len(found)} function(s) over {args.limit} lines')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main())
