# Copyright 2026 The steer_tyre_kinematics authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The README and the documentation pages (doc/*.md) as the tests read them."""

from pathlib import Path
import re

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / 'README.md').read_text(encoding='utf-8')
PAGES = {path.stem: path.read_text(encoding='utf-8')
         for path in sorted((ROOT / 'doc').glob('*.md'))}
# Everything a reader can find: the README, the pages and the validation document.
VALIDATION = (ROOT / 'doc' / 'figures' / 'VALIDATION.md').read_text(encoding='utf-8')
DOCUMENTATION = '\n'.join([README, *PAGES.values(), VALIDATION])
HEADING = re.compile(r'^(#+) (.*)$', re.MULTILINE)


def headings(text=DOCUMENTATION):
    """Return the text of every Markdown heading of text, without its #s."""
    return [match.group(2) for match in HEADING.finditer(text)]


def section(heading):
    """
    Return the text under the one heading of that text, up to the next of its level or above.

    The heading is looked for at any level in the README and the pages, where it may have moved.
    """
    found = [(text, match) for text in (README, *PAGES.values())
             for match in HEADING.finditer(text) if match.group(2) == heading]
    assert len(found) == 1, f'expected one heading {heading!r}, found {len(found)}'
    text, match = found[0]
    level = len(match.group(1))
    end = re.compile(rf'^#{{1,{level}}} ', re.MULTILINE).search(text, match.end())
    return text[match.end():end.start() if end else len(text)]


def table_row(first_cell, text):
    """Return the cells of the one table row of text whose first cell is first_cell."""
    rows = [line for line in text.splitlines() if line.startswith(f'| {first_cell} |')]
    assert len(rows) == 1, f'expected one table row for {first_cell}'
    # Cells split at each | that is not escaped (\|, a | in a cell); given back unescaped.
    return [cell.strip().replace('\\|', '|')
            for cell in re.split(r'(?<!\\)\|', rows[0].strip().strip('|'))]
