//! The document structure: nodes, their entries and children blocks, and
//! `/-` slashdash comments on each. Children blocks are kept on an explicit
//! stack, not by recursion, so no input can overflow the call stack, and
//! they nest at most `max_nesting` deep (deeper trees would overflow the
//! recursion of whoever reads the tree, dropping it included).

use std::borrow::Cow;

use super::ast::{Document, Entry, Node, Span, Value};
use super::chars;
use super::cursor::{Cursor, Result, SyntaxError};

/// What may still follow in a node after its name (the grammar allows
/// entries, then slashdashed children blocks, one children block, and more
/// slashdashed ones).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Phase {
    Entries,
    AfterDroppedBlock,
    AfterBlock,
}

/// A node whose children block is open.
struct Open<'a> {
    node: Node<'a>,
    /// The node's phase when the block opened.
    phase: Phase,
    /// Whether the node is kept (no slashdash on it or around it).
    node_kept: bool,
    /// Whether the block itself is slashdashed.
    slashdashed: bool,
    /// Offset of the `{`, for the "unclosed" error.
    brace: usize,
    /// Where this block's children start in `Parser::finished`.
    first_child: usize,
}

impl Open<'_> {
    fn keeps_children(&self) -> bool {
        self.node_kept && !self.slashdashed
    }
}

struct Parser<'a> {
    cur: Cursor<'a>,
    /// The blocks open around the cursor, outermost first.
    open: Vec<Open<'a>>,
    /// Finished kept nodes of the document and of every open block, each
    /// block's after its parent's.
    finished: Vec<Node<'a>>,
    /// The entries of the node being read (moved out when it is done).
    entries: Vec<Entry<'a>>,
    max_nesting: usize,
}

/// Parses a KDL v2 document whose children blocks nest at most
/// `max_nesting` deep.
pub fn parse(text: &str, max_nesting: usize) -> Result<Document<'_>> {
    let mut p = Parser {
        cur: Cursor::new(text),
        open: Vec::new(),
        finished: Vec::new(),
        entries: Vec::new(),
        max_nesting,
    };
    if let Some(at) = chars::first_disallowed(text) {
        return Err(disallowed(text, at));
    }
    p.cur.eat("\u{FEFF}");
    p.nodes()?;
    Ok(Document { nodes: p.finished })
}

impl<'a> Parser<'a> {
    /// Nodes and the blocks around them, to the end of the input.
    fn nodes(&mut self) -> Result<()> {
        loop {
            self.cur.skip_line_space()?;
            match self.cur.peek() {
                None => return self.end(),
                Some('}') => self.close_block()?,
                Some(_) => self.node()?,
            }
        }
    }

    fn end(&self) -> Result<()> {
        match self.open.last() {
            None => Ok(()),
            Some(block) => Err(self.cur.error_at(
                block.brace,
                "unclosed children block: expected `}` before the end of the input",
            )),
        }
    }

    /// Whether nodes read now are kept (no block around them is dropped).
    fn keeping(&self) -> bool {
        self.open.last().is_none_or(Open::keeps_children)
    }

    /// A node up to its terminator or its children block.
    fn node(&mut self) -> Result<()> {
        let dropped = self.slashdash()?;
        let start = self.cur.pos;
        if self.cur.peek() == Some('(') {
            self.type_annotation()?;
            self.cur.skip_node_space()?;
        }
        let name = self.cur.string("a node name")?;
        let node = Node {
            name,
            span: Span {
                start,
                end: self.cur.pos,
            },
            entries: Vec::new(),
            children: None,
        };
        let kept = !dropped && self.keeping();
        self.rest_of_node(node, Phase::Entries, kept)
    }

    /// `/-` and the line space after it; whether there was one.
    fn slashdash(&mut self) -> Result<bool> {
        if !self.cur.eat("/-") {
            return Ok(false);
        }
        self.cur.skip_line_space()?;
        Ok(true)
    }

    /// After the name (or a children block): entries, children blocks and
    /// the terminator. Stops at a `{`, leaving the node open.
    fn rest_of_node(&mut self, mut node: Node<'a>, phase: Phase, kept: bool) -> Result<()> {
        loop {
            let spaced = self.cur.skip_node_space()?;
            let at = self.cur.pos;
            if self.cur.starts_with("/-") {
                self.slashdash()?;
                if self.cur.peek() == Some('{') {
                    return self.open_block(node, phase, kept, true);
                }
                if phase != Phase::Entries {
                    return Err(self.cur.error_at(at, SLASHDASH_AFTER_BLOCK));
                }
                self.entry()?;
                continue;
            }
            match self.cur.peek() {
                Some('{') if phase == Phase::AfterBlock => {
                    return Err(self.cur.error_at(at, "a node has at most one children block"))
                }
                Some('{') => return self.open_block(node, phase, kept, false),
                None | Some('}') => return self.finish(node, kept),
                Some(';') => {
                    self.cur.pos += 1;
                    return self.finish(node, kept);
                }
                _ if self.cur.eat_newline() || self.cur.skip_line_comment() => {
                    return self.finish(node, kept)
                }
                _ if phase != Phase::Entries => return Err(self.cur.error_at(at, AFTER_BLOCK)),
                _ if !spaced => {
                    return Err(self.cur.expected(
                        "whitespace, `;`, a newline or a children block `{` after a node's name or entry",
                    ))
                }
                _ => {
                    let entry = self.entry()?;
                    if kept {
                        node.span.end = entry.span.end;
                        self.entries.push(entry);
                    }
                }
            }
        }
    }

    /// An argument `value` or a property `key=value` (either may be
    /// slashdashed away by the caller).
    fn entry(&mut self) -> Result<Entry<'a>> {
        let start = self.cur.pos;
        if self.cur.peek() == Some('(') {
            let value = self.typed_value()?;
            return Ok(self.entry_at(start, None, value));
        }
        let value = self.cur.value()?;
        let Value::String(key) = value else {
            return Ok(self.entry_at(start, None, value));
        };
        let after_key = self.cur.pos;
        self.cur.skip_node_space()?;
        if !self.cur.eat("=") {
            self.cur.pos = after_key;
            return Ok(self.entry_at(start, None, Value::String(key)));
        }
        self.cur.skip_node_space()?;
        let value = self.typed_value()?;
        Ok(self.entry_at(start, Some(key), value))
    }

    fn entry_at(&self, start: usize, name: Option<Cow<'a, str>>, value: Value<'a>) -> Entry<'a> {
        let end = self.cur.pos;
        Entry {
            name,
            value,
            span: Span { start, end },
            scope: 0,
        }
    }

    /// A value with an optional type annotation (which is ignored).
    fn typed_value(&mut self) -> Result<Value<'a>> {
        if self.cur.peek() == Some('(') {
            self.type_annotation()?;
            self.cur.skip_node_space()?;
        }
        self.cur.value()
    }

    /// `(type)`: read and ignored.
    fn type_annotation(&mut self) -> Result<()> {
        self.cur.pos += 1;
        self.cur.skip_node_space()?;
        self.cur.string("a type name")?;
        self.cur.skip_node_space()?;
        if !self.cur.eat(")") {
            return Err(self.cur.expected("`)` closing the type annotation"));
        }
        Ok(())
    }

    /// Opens the children block at the cursor.
    fn open_block(
        &mut self,
        mut node: Node<'a>,
        phase: Phase,
        node_kept: bool,
        slashdashed: bool,
    ) -> Result<()> {
        let brace = self.cur.pos;
        if self.open.len() >= self.max_nesting {
            return Err(self.cur.error_at(
                brace,
                format!("nesting deeper than {} levels", self.max_nesting),
            ));
        }
        self.cur.pos += 1;
        if node_kept && phase == Phase::Entries {
            // The block's nodes read their entries into the same buffer.
            node.entries = self.entries.drain(..).collect();
        }
        self.open.push(Open {
            node,
            phase,
            node_kept,
            slashdashed,
            brace,
            first_child: self.finished.len(),
        });
        Ok(())
    }

    /// At a `}`: closes the innermost block and reads the rest of its node.
    fn close_block(&mut self) -> Result<()> {
        let Some(block) = self.open.pop() else {
            return Err(self
                .cur
                .error_at(self.cur.pos, "unexpected `}` outside any children block"));
        };
        self.cur.pos += 1;
        let keeps_children = block.keeps_children();
        let mut node = block.node;
        if keeps_children {
            node.children = Some(self.finished.drain(block.first_child..).collect());
            node.span.end = self.cur.pos;
        }
        let phase = match block.phase {
            Phase::Entries | Phase::AfterDroppedBlock if block.slashdashed => {
                Phase::AfterDroppedBlock
            }
            _ => Phase::AfterBlock,
        };
        self.rest_of_node(node, phase, block.node_kept)
    }

    /// A node is done: kept ones join the innermost open block's children
    /// (or the document).
    fn finish(&mut self, mut node: Node<'a>, kept: bool) -> Result<()> {
        if kept {
            if !self.entries.is_empty() {
                node.entries = self.entries.drain(..).collect();
            }
            self.finished.push(node);
        } else {
            self.entries.clear();
        }
        Ok(())
    }
}

const AFTER_BLOCK: &str = "expected `;`, a newline or `}` to end the node after its children block";

const SLASHDASH_AFTER_BLOCK: &str = "after a children block, `/-` may only comment out another \
    children block; end the node with `;` or a newline first";

fn disallowed(text: &str, at: usize) -> SyntaxError {
    let c = text[at..].chars().next().unwrap_or_default() as u32;
    SyntaxError {
        offset: at,
        message: format!(
            "U+{c:04X} may not appear in a KDL document (write it as `\\u{{{c:x}}}` in a quoted string)"
        ),
    }
}
