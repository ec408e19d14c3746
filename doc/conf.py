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

``make docs`` builds it into build/docs with the environment's Sphinx; the pages are MyST
Markdown, the Python API comes from the docstrings (numpydoc style, through napoleon).
"""

import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
PACKAGE_XML = os.path.join(ROOT, 'package.xml')
# rosdoc2 runs this file from a wrapping conf.py of its own, elsewhere, and sets the path and the
# version itself.
if os.path.isfile(PACKAGE_XML):
    sys.path.insert(0, ROOT)
    with open(PACKAGE_XML, encoding='utf-8') as package:
        release = version = re.search(r'<version>([^<]+)</version>', package.read()).group(1)

project = 'steer_tyre_kinematics'
author = 'The steer_tyre_kinematics authors'
copyright = f'2026, {author}'  # noqa: A001 (Sphinx's name for it)

extensions = ['myst_parser', 'sphinx.ext.autodoc', 'sphinx.ext.napoleon']
source_suffix = {'.md': 'markdown'}
# figures/ holds the figures and VALIDATION.md, which validation.md includes.
exclude_patterns = ['_build', 'figures']
myst_heading_anchors = 4
myst_enable_extensions = ['dollarmath']
napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_member_order = 'bysource'
autodoc_default_options = {'members': True, 'show-inheritance': False}
html_theme = 'furo'
html_title = project


def escape_bars(app, what, name, obj, options, lines):
    """
    Escape '|' in docstrings, which write absolute values and norms as |x| (plain-text maths).

    reStructuredText would read |x| as a substitution reference; escaped, it shows as written.
    """
    lines[:] = [line.replace('|', r'\|') for line in lines]


def setup(app):
    """Register escape_bars for every docstring autodoc reads."""
    app.connect('autodoc-process-docstring', escape_bars)
