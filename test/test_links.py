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

"""
Every link of the README and of the site resolves: files, anchors of headings, images.

Twice: in the Markdown sources, as a repository browser shows them (README.md, doc/*.md,
doc/figures/VALIDATION.md), and in the HTML of the site as Sphinx builds it (make docs), where
the README's parts on the front page link the pages.
"""

from pathlib import Path
import subprocess
import sys

from links import broken_html_links
from links import broken_markdown_links
from links import markdown_targets
from links import references
import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [ROOT / 'README.md', *sorted((ROOT / 'doc').glob('*.md')),
           ROOT / 'doc' / 'figures' / 'VALIDATION.md']


@pytest.fixture(scope='module')
def site(tmp_path_factory):
    output = tmp_path_factory.mktemp('site')
    completed = subprocess.run(
        [sys.executable, '-m', 'sphinx', '-E', '-q', '-b', 'html', str(ROOT / 'doc'),
         str(output)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    return output


@pytest.mark.parametrize('source', SOURCES, ids=lambda path: path.name)
def test_every_link_of_the_sources_resolves(source):
    assert broken_markdown_links(source) == []


def test_the_readme_links_the_pages_and_shows_the_headline_figure():
    targets = markdown_targets(ROOT / 'README.md')
    assert 'doc/figures/axle_steering_wheel_torque.png' in targets
    assert {f'doc/{page.name}' for page in (ROOT / 'doc').glob('*.md')} - {
        'doc/index.md', 'doc/validation.md'} <= set(targets)


def test_every_link_of_the_site_resolves(site):
    assert (site / 'index.html').is_file()
    assert broken_html_links(site) == []


def test_the_front_page_links_the_pages_and_shows_the_figure(site):
    front = references(site / 'index.html')
    assert '_images/axle_steering_wheel_torque.png' in front.addresses
    assert 'axle_node.html#the-steered-axle-node-steer-axle-node' in front.addresses
    assert {'two-commands-on-a-fresh-machine', 'on-a-ros-2-jazzy-install'} <= front.ids


def test_a_broken_link_is_found(tmp_path):
    (tmp_path / 'page.md').write_text('# A page\n\n## Its part\n', encoding='utf-8')
    (tmp_path / 'figure.png').write_bytes(b'')
    source = tmp_path / 'source.md'
    source.write_text(
        '# Links\n\n[fine](page.md#its-part) [fine](#links) ![fine](figure.png) '
        '[web](https://example.com/x.md) `[code](nowhere.md)`\n\n```sh\n[code](none.md)\n```\n'
        '[gone](nowhere.md) [no part](page.md#another-part) ![gone](nowhere.png) '
        '[no part here](#nothing)\n<img src="gone.png">\n', encoding='utf-8')
    assert broken_markdown_links(source) == [
        'source.md: nowhere.md (no such file)',
        'source.md: page.md#another-part (no heading with that anchor)',
        'source.md: nowhere.png (no such file)',
        'source.md: #nothing (no heading with that anchor)',
        'source.md: gone.png (no such file)']
    (tmp_path / 'a.html').write_text(
        '<p id="top"><a href="b.html#part">fine</a><a href="#top">fine</a>'
        '<a href="https://example.com/">web</a><a href="b.html#gone">gone</a>'
        '<img src="figure.png"><img src="gone.png"><a href="c.html">gone</a></p>',
        encoding='utf-8')
    (tmp_path / 'b.html').write_text('<h2 id="part">Part</h2>', encoding='utf-8')
    assert broken_html_links(tmp_path) == [
        'a.html: b.html#gone (no element with that id)',
        'a.html: gone.png (no such file)',
        'a.html: c.html (no such file)']
