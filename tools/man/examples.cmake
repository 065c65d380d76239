# cmake -DPAGE=FILE -P examples.cmake: help2man's example lines (a `$ `
# line of --help, set in a constant-width font) kept as they are, unfilled,
# so that a long command is never broken inside a word or at a hyphen of
# an option, and can be copied from the page as it is.
file(READ ${PAGE} _text)
string(REGEX REPLACE "\n(\\\\f\\(CW\\$ [^\n]*)" "\n.nf\n\\1\n.fi" _text "${_text}")
file(WRITE ${PAGE} "${_text}")
