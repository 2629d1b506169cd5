//! `htnc fmt`: one canonical layout for `.htn` files, comments kept where they belong.
//!
//! A list that fits in the line width is printed on one line. A longer one is broken: a list
//! headed by a symbol hangs its arguments under the first one (`(:method (move ?b ?dest)` and
//! each label, precondition and subtask list below `(move`), `defdomain` and `defproblem` keep
//! their names on the first line and indent the rest by two; a list of lists (preconditions,
//! effects, subtasks) is filled, as many elements per line as fit, aligned after its `(`; the
//! list of a domain's items has one item per line. A comment on a line of its own stays on a
//! line of its own before the element it preceded; a comment after an element on the same line
//! stays after it. One blank line is kept where the source had any. Tokens are printed exactly
//! as written (case, number spelling, strings), so the reader reads the same forms back.

use super::SyntaxError;
use super::tokens::{Token, TokenKind, tokens};
use crate::source::{Language, Source, Span};

/// The line width the layout aims at (a longer atom still goes on one line).
pub const WIDTH: usize = 100;

/// Why a source is not formatted.
#[derive(Debug)]
pub enum Unformattable {
    /// It does not read: an unbalanced text cannot be laid out without guessing.
    Syntax(Vec<SyntaxError>),
    /// HDDL has layout conventions of its own.
    Language(Language),
}

/// The canonical layout of a `.htn` or SHOP2 source.
pub fn format_source(source: &Source) -> Result<String, Unformattable> {
    let language = source.language();
    if language == Language::Hddl {
        return Err(Unformattable::Language(language));
    }
    let (_, errors) = super::parse_sexps(source, &super::Arena::default());
    if !errors.is_empty() {
        return Err(Unformattable::Syntax(errors));
    }
    Ok(format(&source.text))
}

/// The canonical layout of a text that reads without syntax errors (see `format_source`).
pub fn format(text: &str) -> String {
    let tree = Tree::read(text);
    let mut p = Printer { text, out: String::with_capacity(text.len() + text.len() / 8) };
    for (i, item) in tree.items.iter().enumerate() {
        match &item.elem {
            Elem::Comment { trailing: true, .. } if i > 0 => p.out.push(' '),
            _ if i > 0 => p.newline(0, item.blank_before),
            _ => {}
        }
        p.elem(&item.elem, 0, 0, Context::Top);
    }
    if !p.out.is_empty() {
        p.out.push('\n');
    }
    p.out
}

/// A list, atom or comment with what came before it.
struct Item {
    elem: Elem,
    /// Whether the source had a blank line before it.
    blank_before: bool,
}

enum Elem {
    List(Vec<Item>),
    Atom(Span, TokenKind),
    /// A comment; `trailing` when it follows another token on the same line.
    Comment {
        span: Span,
        trailing: bool,
        line: bool,
    },
}

struct Tree {
    items: Vec<Item>,
}

impl Tree {
    /// The lists of the token stream. A stray `)` is dropped and an unclosed list closed at the
    /// end: the caller formats only texts the reader accepts, where neither happens.
    fn read(text: &str) -> Tree {
        // The lists still open, each with whether a blank line came before its `(`.
        let mut open: Vec<(Vec<Item>, bool)> = vec![(Vec::new(), false)];
        let mut previous: Option<Token> = None;
        for token in tokens(text) {
            let gap = &text[previous.map_or(0, |t| t.span.end as usize)..token.span.start as usize];
            let blank_before = gap.matches('\n').count() >= 2;
            let same_line = previous.is_some() && !gap.contains('\n');
            previous = Some(token);
            let elem = match token.kind {
                TokenKind::Open => {
                    open.push((Vec::new(), blank_before));
                    continue;
                }
                TokenKind::Close if open.len() == 1 => continue,
                TokenKind::Close => {
                    let (items, blank_before) = open.pop().unwrap_or_default();
                    push(&mut open, Item { elem: Elem::List(items), blank_before });
                    continue;
                }
                kind if kind.is_comment() => {
                    Elem::Comment { span: token.span, trailing: same_line, line: kind == TokenKind::LineComment }
                }
                kind => Elem::Atom(token.span, kind),
            };
            push(&mut open, Item { elem, blank_before });
        }
        while open.len() > 1 {
            let (items, blank_before) = open.pop().unwrap_or_default();
            push(&mut open, Item { elem: Elem::List(items), blank_before });
        }
        Tree { items: open.pop().map(|(items, _)| items).unwrap_or_default() }
    }
}

fn push(open: &mut [(Vec<Item>, bool)], item: Item) {
    if let Some((top, _)) = open.last_mut() {
        top.push(item);
    }
}

/// Where a list stands, for the forms laid out in a way of their own.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Context {
    Top,
    /// Inside `(defdomain NAME …)`: its list of items has one item per line.
    Domain,
    /// A domain's items: operators and methods are always broken.
    Items,
    Other,
}

struct Printer<'t> {
    text: &'t str,
    out: String,
}

impl Printer<'_> {
    fn slice(&self, span: Span) -> &str {
        &self.text[span.start as usize..span.end as usize]
    }

    /// The column the next character goes to.
    fn column(&self) -> usize {
        self.out[self.out.rfind('\n').map_or(0, |i| i + 1)..].chars().count()
    }

    fn newline(&mut self, indent: usize, blank: bool) {
        while self.out.ends_with(' ') {
            self.out.pop();
        }
        self.out.push('\n');
        if blank {
            self.out.push('\n');
        }
        self.out.extend(std::iter::repeat_n(' ', indent));
    }

    /// The element on one line, if it can be (no comment, blank line or line break inside),
    /// and no wider than `room`.
    fn flat(&self, elem: &Elem, room: usize) -> Option<String> {
        let mut out = String::new();
        self.flat_into(elem, room, &mut out).then_some(out)
    }

    fn flat_into(&self, elem: &Elem, room: usize, out: &mut String) -> bool {
        match elem {
            Elem::Atom(span, _) => {
                let s = self.slice(*span);
                out.push_str(s);
                !s.contains('\n') && out.chars().count() <= room
            }
            Elem::Comment { .. } => false,
            Elem::List(items) => {
                out.push('(');
                for (i, item) in items.iter().enumerate() {
                    if item.blank_before && i > 0 {
                        return false;
                    }
                    if i > 0 {
                        out.push(' ');
                    }
                    if !self.flat_into(&item.elem, room, out) {
                        return false;
                    }
                }
                out.push(')');
                out.chars().count() <= room
            }
        }
    }

    /// Prints an element at column `col`, followed directly by `trail` closing parentheses.
    fn elem(&mut self, elem: &Elem, col: usize, trail: usize, cx: Context) {
        match elem {
            Elem::Atom(span, _) | Elem::Comment { span, .. } => {
                let s = self.slice(*span).to_string();
                self.out.push_str(&s);
            }
            Elem::List(items) => {
                let layout = self.layout(items, col, cx);
                match self.flat(elem, WIDTH.saturating_sub(col + trail)).filter(|_| !layout.always_broken) {
                    Some(flat) => self.out.push_str(&flat),
                    None => self.broken(items, col, trail, &layout),
                }
            }
        }
    }

    /// How a list is broken over lines, by its head.
    fn layout(&self, items: &[Item], col: usize, cx: Context) -> Layout {
        let head = match items.first().map(|i| &i.elem) {
            Some(Elem::Atom(span, TokenKind::Symbol)) => Some(self.slice(*span).to_lowercase()),
            _ => None,
        };
        let hang = |h: &str| {
            let at = col + 1 + h.chars().count() + 1;
            let second = items.get(1).is_some_and(|i| !matches!(i.elem, Elem::Comment { .. }) && !i.blank_before);
            (second && at <= WIDTH / 2).then_some(at)
        };
        let mut layout = Layout {
            first_line: 1,
            indent: col + 2,
            fill: false,
            branch_starts: Vec::new(),
            always_broken: false,
            inner: Context::Other,
        };
        match head.as_deref() {
            Some("defdomain") => {
                layout.first_line = 2;
                layout.always_broken = true;
                layout.inner = Context::Domain;
            }
            Some("defproblem") => layout.first_line = 3,
            Some(h) => {
                if let Some(at) = hang(h) {
                    layout.first_line = 2;
                    layout.indent = at;
                }
                if cx == Context::Items {
                    layout.always_broken = self.always_broken(h, items);
                }
                if let Some(parts) = branch_parts(h) {
                    // Each branch on a line of its own: label, precondition and subtasks (or
                    // an axiom's tail), filled.
                    layout.fill = true;
                    layout.branch_starts = self.branch_starts(items, parts);
                }
            }
            None => {
                layout.indent = col + 1;
                layout.fill = cx != Context::Domain;
                layout.always_broken = cx == Context::Domain;
                if cx == Context::Domain {
                    layout.inner = Context::Items;
                }
            }
        }
        layout
    }

    /// Whether a domain item is broken even when it fits: an operator unless its lists are
    /// all empty, a method unless it has one unlabelled branch.
    fn always_broken(&self, head: &str, items: &[Item]) -> bool {
        let empty = |i: &Item| match &i.elem {
            Elem::List(items) => items.is_empty(),
            Elem::Atom(span, TokenKind::Symbol) => self.slice(*span).eq_ignore_ascii_case("nil"),
            _ => false,
        };
        match head {
            ":operator" => !items.iter().skip(2).all(empty),
            ":method" => self.branch_starts(items, 2).len() != 1 || self.is_label(&items[2].elem),
            _ => false,
        }
    }

    fn is_label(&self, elem: &Elem) -> bool {
        matches!(elem, Elem::Atom(span, TokenKind::Symbol) if !self.slice(*span).eq_ignore_ascii_case("nil"))
    }

    /// The positions in a method's or axiom's items (its head at 0) where a branch begins:
    /// `[LABEL] PART…` (a label is a symbol other than `nil`, as the reader has it).
    fn branch_starts(&self, items: &[Item], parts: usize) -> Vec<usize> {
        let forms: Vec<usize> = (0..items.len()).filter(|&i| !matches!(items[i].elem, Elem::Comment { .. })).collect();
        let mut starts = Vec::new();
        let mut p = 2;
        while let Some(&i) = forms.get(p) {
            starts.push(i);
            p += parts + usize::from(self.is_label(&items[i].elem));
        }
        starts
    }

    /// A list over several lines; `col` is the column of its `(`.
    fn broken(&mut self, items: &[Item], col: usize, trail: usize, layout: &Layout) {
        self.out.push('(');
        let last = items.len().saturating_sub(1);
        // After a line comment, or an own-line one, the next item starts a line; so does the
        // item after one laid over several lines.
        let (mut break_next, mut after_broken) = (false, false);
        for (i, item) in items.iter().enumerate() {
            let at = if i == 0 { col + 1 } else { layout.indent };
            if let Elem::Comment { trailing, line, .. } = item.elem {
                if trailing {
                    self.out.push(' ');
                } else {
                    self.newline(at, item.blank_before && i > 0);
                }
                self.elem(&item.elem, at, 0, layout.inner);
                break_next = line || !trailing;
                continue;
            }
            // The closing parentheses right after the last item must fit too.
            let closers = if i == last { trail + 1 } else { 0 };
            if i > 0 {
                let forced = break_next || after_broken || item.blank_before || layout.branch_starts.contains(&i);
                let same_line = !forced
                    && (i < layout.first_line
                        || layout.fill
                            && self
                                .flat(&item.elem, WIDTH)
                                .is_some_and(|f| self.column() + 1 + f.chars().count() + closers <= WIDTH));
                if same_line {
                    self.out.push(' ');
                } else {
                    self.newline(at, item.blank_before);
                }
            } else if break_next || after_broken {
                self.newline(at, false);
            }
            let (here, before) = (self.column(), self.out.len());
            self.elem(&item.elem, here, closers, layout.inner);
            // Nothing continues the last line of an element laid over several.
            after_broken = self.out[before..].contains('\n');
            break_next = false;
        }
        if break_next {
            self.newline(layout.indent, false);
        }
        self.out.push(')');
    }
}

/// How many parts a branch of the form has after its label: a method's precondition and
/// subtasks, an axiom's tail.
fn branch_parts(head: &str) -> Option<usize> {
    match head {
        ":method" => Some(2),
        ":-" => Some(1),
        _ => None,
    }
}

/// How a broken list is laid out.
struct Layout {
    /// How many items (the head included) stay on the line of the `(`.
    first_line: usize,
    /// The column of the items on later lines.
    indent: usize,
    /// Whether later items share lines while they fit.
    fill: bool,
    /// Items that start a line whatever fits (a method's branches).
    branch_starts: Vec<usize>,
    /// Broken even when it would fit on one line (a domain's items, operators and methods).
    always_broken: bool,
    /// The context of its own lists.
    inner: Context,
}
