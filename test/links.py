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
Where the links of Markdown files and of a built site lead (test_links, test_rosdoc2).

A local link resolves when its file exists and, with an anchor, the heading (Markdown: GitHub's
and MyST's slug of its title) or the element (HTML: its id) of that anchor does.
"""

from html.parser import HTMLParser
import re
from urllib.parse import unquote
from urllib.parse import urlsplit

from myst_parser.slugs import github_slugify

FENCE = re.compile(r'^(```|~~~).*?^\1', re.MULTILINE | re.DOTALL)
INLINE_CODE = re.compile(r'(`+)(?!`).*?(?<!`)\1(?!`)', re.DOTALL)
# [text](target) and ![alt](target), the text holding no brackets but [nested] ones.
LINK = re.compile(r'\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^()\s>]+)>?(?:\s+"[^"]*")?\s*\)')
IMAGE_TAG = re.compile(r'<img\s[^>]*\bsrc="([^"]+)"')
HEADING = re.compile(r'^#{1,6}[ \t]+(.+?)[ \t]*#*[ \t]*$', re.MULTILINE)
HEADING_LINK = re.compile(r'\[([^\]]*)\]\([^)]*\)')
INCLUDE = re.compile(r'^```\{include\}\s+(\S+)', re.MULTILINE)


def prose(text):
    """Return text without its code blocks and code spans, where brackets are not links."""
    return INLINE_CODE.sub('', FENCE.sub('', text))


def anchors(path):
    """
    Return the anchors of a Markdown file's headings: GitHub's slugs, MyST's too.

    A page that includes another (validation.md, index.md) has its headings too, as in the site.
    """
    text = path.read_text(encoding='utf-8')
    titles = HEADING.findall(FENCE.sub('', text))
    return {github_slugify(HEADING_LINK.sub(r'\1', title)) for title in titles}.union(
        *(anchors(path.parent / included) for included in INCLUDE.findall(text)))


def markdown_targets(path):
    """Return every local target a Markdown file links or shows, as written."""
    text = prose(path.read_text(encoding='utf-8'))
    return [target for target in LINK.findall(text) + IMAGE_TAG.findall(text)
            if not urlsplit(target).scheme]


def broken_markdown_links(path):
    """Return 'file: target (reason)' for each local link of a Markdown file that leads nowhere."""
    broken = []
    for target in markdown_targets(path):
        address = urlsplit(target)
        linked = (path.parent / unquote(address.path)).resolve() if address.path else path
        if not linked.exists():
            broken.append(f'{path.name}: {target} (no such file)')
        elif address.fragment and linked.suffix == '.md' and address.fragment not in anchors(
                linked):
            broken.append(f'{path.name}: {target} (no heading with that anchor)')
    return broken


class _References(HTMLParser):
    """The ids an HTML page defines and the href and src addresses it refers to."""

    def __init__(self):
        super().__init__()
        self.ids = set()
        self.addresses = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name == 'id':
                self.ids.add(value)
            elif name in ('href', 'src') and value:
                self.addresses.append(value)


def references(page):
    """Return the ids and addresses of an HTML page."""
    parser = _References()
    parser.feed(page.read_text(encoding='utf-8'))
    return parser


def broken_html_links(site):
    """Return 'page: address (reason)' for each local href or src of a site that leads nowhere."""
    pages = {page: references(page) for page in sorted(site.rglob('*.html'))}
    broken = []
    for page, found in pages.items():
        for address in found.addresses:
            parts = urlsplit(address)
            if parts.scheme or parts.netloc:
                continue
            linked = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            name = page.relative_to(site)
            if not linked.exists():
                broken.append(f'{name}: {address} (no such file)')
            elif parts.fragment and linked.suffix == '.html' and unquote(parts.fragment) not in (
                    pages[linked] if linked in pages else references(linked)).ids:
                broken.append(f'{name}: {address} (no element with that id)')
    return broken
