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
Sphinx configuration of the documentation site, in rosdoc2's layout (doc/conf.py, doc/index).

``make docs`` builds it into build/docs with the environment's Sphinx; ``make rosdoc2`` builds it
as docs.ros.org does, with ``rosdoc2 build --package-path .``. The pages are MyST Markdown, the
Python API comes from the docstrings (numpydoc style, through napoleon).

rosdoc2 copies doc/ into a build folder of its own, writes a conf.py there that runs this file
(by its path, with exec), and adds pages of its own: sphinx-apidoc's (.rst, which this site does
not read: doc/api.md is the API page), a second copy of doc/ (user_docs/) and one of the README
(standard_docs/). So this file finds the package from its own path, not from ``__file__`` (the
wrapping conf.py's), and leaves rosdoc2's copies out.
"""

import ast
import os
import re
import sys


def this_file():
    """
    Return the path of this conf.py, also when rosdoc2 runs it from its wrapping conf.py.

    The wrapping conf.py (``__file__`` then) runs this one with a line of its own that starts
    ``exec(open("<the path of this file>").read())``; a plain Sphinx build runs this one itself.
    """
    with open(__file__, encoding='utf-8') as conf:
        wrapping = re.search(r'^exec\(open\((".*?")\)\.read\(\)\)', conf.read(), re.MULTILINE)
    return ast.literal_eval(wrapping.group(1)) if wrapping else os.path.abspath(__file__)


WRAPPED = this_file() != os.path.abspath(__file__)
ROOT = os.path.dirname(os.path.dirname(this_file()))
README = os.path.join(ROOT, 'README.md')
sys.path.insert(0, ROOT)  # autodoc imports the package from the source tree
with open(os.path.join(ROOT, 'package.xml'), encoding='utf-8') as package:
    release = version = re.search(r'<version>([^<]+)</version>', package.read()).group(1)

project = 'steer_tyre_kinematics'
author = 'The steer_tyre_kinematics authors'
copyright = f'2026, {author}'  # noqa: A001 (Sphinx's name for it)

extensions = ['myst_parser', 'sphinx.ext.autodoc', 'sphinx.ext.napoleon']
source_suffix = {'.md': 'markdown'}
# Only Markdown is read: rosdoc2's own pages (its index.rst, sphinx-apidoc's) are .rst.
# figures/ holds the figures and VALIDATION.md, which validation.md includes. Under rosdoc2, its
# second copy of doc/ (user_docs/) and its copy of the README (standard_docs/, whose links are
# relative to the repository) are left out: the front page is index.md, as here.
exclude_patterns = ['_build', 'figures'] + (['user_docs', 'standard_docs'] if WRAPPED else [])
myst_heading_anchors = 4
myst_enable_extensions = ['dollarmath']
napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_member_order = 'bysource'
autodoc_default_options = {'members': True, 'show-inheritance': False}
html_theme = 'furo'
html_title = project
html_static_path = ['_static']
html_css_files = ['site.css']


def escape_bars(app, what, name, obj, options, lines):
    """
    Escape '|' in docstrings, which write absolute values and norms as |x| (plain-text maths).

    reStructuredText would read |x| as a substitution reference; escaped, it shows as written.
    """
    lines[:] = [line.replace('|', r'\|') for line in lines]


def readme_wherever_doc_is(app, docname, source):
    """Point a page's include of ../README.md at the README, also from rosdoc2's copy of doc/."""
    source[0] = source[0].replace('{include} ../README.md',
                                  '{include} ' + os.path.relpath(README, app.srcdir))


def readme_links_in_the_site(app, relative_path, parent_docname, content):
    """Make the README's links to the pages (doc/x.md, doc/figures/x.png) the site's (x.md)."""
    if os.path.normpath(os.path.join(app.srcdir, relative_path)) == os.path.normpath(README):
        content[0] = content[0].replace('](doc/', '](')


def setup(app):
    """Register escape_bars for every docstring autodoc reads, and the README's inclusion."""
    app.connect('autodoc-process-docstring', escape_bars)
    app.connect('source-read', readme_wherever_doc_is)
    app.connect('include-read', readme_links_in_the_site)
