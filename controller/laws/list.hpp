// The built-in laws, each named once, in the paper's order (pd first): the X-macro list
// from which LawId, allLaws(), paperLaws() and the law table are made.  Each line is
//   WALKER_LAW(name, equation)
// with `name` the file controller/laws/<name>.cpp that defines the law (WALKER_DEFINE_LAW,
// law_file.hpp) and `equation` its equation number in the paper (0: not a law of the paper).
// Adding a built-in law: its file, its line here, its test and the docs
// (docs/dev.md "Adding a law").  A law of your own needs no line: registerLaw.
//
// No include guard: the includer defines WALKER_LAW, includes this file, undefines it.
WALKER_LAW(pd, 0)
WALKER_LAW(eq2, 2)
WALKER_LAW(eq8, 8)
WALKER_LAW(eq10, 10)
WALKER_LAW(eq12, 12)
WALKER_LAW(eq15, 15)
WALKER_LAW(eq22, 22)
WALKER_LAW(eq25, 25)
WALKER_LAW(eq27, 27)
WALKER_LAW(eq36, 36)
