//! A matrix of yes/no cells, one row per item and one column per question (readings × claims), with categorical
//! strips beside the rows that show what each row is (its robust law, its Ω, …), a key and notes.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{FONT, Figure, PlotError, draw_error};

/// A categorical strip: one colour per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    /// Its header (`robust`).
    pub name: String,
    /// The categories, `(label, colour)`.
    pub categories: Vec<(String, RGBColor)>,
    /// Each row's category (an index into `categories`).
    pub rows: Vec<usize>,
}

/// A yes/no matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct YesNoMatrix {
    /// The title.
    pub title: String,
    /// Column headers, short (`a`, `b`, …).
    pub columns: Vec<String>,
    /// What each column means, one line each, drawn in the key.
    pub column_key: Vec<String>,
    /// The cells, row after row (`rows[r][c]`).
    pub rows: Vec<Vec<bool>>,
    /// Strips drawn left of the cells.
    pub strips: Vec<Strip>,
    /// Lines of text under the matrix.
    pub notes: Vec<String>,
}

const YES: RGBColor = RGBColor(0, 109, 44);
const NO: RGBColor = RGBColor(232, 232, 232);
const TITLE: u32 = 44;
const HEADER: u32 = 34;
const CELL_WIDTH: u32 = 34;
const STRIP_WIDTH: u32 = 58;
const KEY_WIDTH: u32 = 470;
const LINE: u32 = 20;
const LEFT: u32 = 16;

impl YesNoMatrix {
    fn row_height(&self) -> u32 {
        match self.rows.len() {
            0..=40 => 14,
            41..=120 => 6,
            _ => 3,
        }
    }

    fn key_lines(&self) -> usize {
        self.column_key.len() + 2 + self.strips.iter().map(|s| s.categories.len() + 2).sum::<usize>()
    }
}

impl Figure for YesNoMatrix {
    fn size(&self) -> (u32, u32) {
        let matrix_width = LEFT + STRIP_WIDTH * self.strips.len() as u32 + CELL_WIDTH * self.columns.len() as u32;
        let body = (self.row_height() * self.rows.len() as u32).max(LINE * self.key_lines() as u32);
        let notes = LINE * self.notes.len() as u32 + 16;
        (matrix_width + 24 + KEY_WIDTH, TITLE + HEADER + body + notes)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (width, height) = self.size();
        root.fill(&WHITE).map_err(draw_error)?;
        let title = TextStyle::from((FONT, 21).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(&self.title, &title, ((width / 2) as i32, (TITLE / 2) as i32)).map_err(draw_error)?;
        let header = TextStyle::from((FONT, 15).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
        let text = TextStyle::from((FONT, 15).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let top = (TITLE + HEADER) as i32;
        let row_height = self.row_height() as i32;
        let mut x = LEFT as i32;
        for strip in &self.strips {
            root.draw_text(&strip.name, &header, (x + STRIP_WIDTH as i32 / 2 - 2, top - 6)).map_err(draw_error)?;
            for (r, category) in strip.rows.iter().enumerate() {
                let colour = strip.categories.get(*category).map_or(BLACK, |c| c.1);
                let y = top + r as i32 * row_height;
                root.draw(&Rectangle::new([(x, y), (x + STRIP_WIDTH as i32 - 4, y + row_height)], colour.filled()))
                    .map_err(draw_error)?;
            }
            x += STRIP_WIDTH as i32;
        }
        for (c, column) in self.columns.iter().enumerate() {
            let left = x + c as i32 * CELL_WIDTH as i32;
            root.draw_text(column, &header, (left + CELL_WIDTH as i32 / 2, top - 6)).map_err(draw_error)?;
            for (r, row) in self.rows.iter().enumerate() {
                let colour = if row.get(c).copied().unwrap_or(false) { YES } else { NO };
                let y = top + r as i32 * row_height;
                root.draw(&Rectangle::new(
                    [(left + 1, y), (left + CELL_WIDTH as i32 - 1, y + row_height)],
                    colour.filled(),
                ))
                .map_err(draw_error)?;
            }
        }
        let mut y = top + LINE as i32 / 2;
        let key_x = x + (CELL_WIDTH * self.columns.len() as u32) as i32 + 24;
        let swatch = |y: i32, colour: RGBColor| Rectangle::new([(key_x, y - 6), (key_x + 14, y + 6)], colour.filled());
        root.draw(&swatch(y, YES)).map_err(draw_error)?;
        root.draw_text("holds", &text, (key_x + 20, y)).map_err(draw_error)?;
        root.draw(&swatch(y + LINE as i32, NO)).map_err(draw_error)?;
        root.draw_text("does not hold", &text, (key_x + 20, y + LINE as i32)).map_err(draw_error)?;
        y += 2 * LINE as i32;
        for line in &self.column_key {
            root.draw_text(line, &text, (key_x, y)).map_err(draw_error)?;
            y += LINE as i32;
        }
        for strip in &self.strips {
            y += LINE as i32 / 2;
            root.draw_text(&format!("{}:", strip.name), &text, (key_x, y)).map_err(draw_error)?;
            y += LINE as i32;
            for (label, colour) in &strip.categories {
                root.draw(&swatch(y, *colour)).map_err(draw_error)?;
                root.draw_text(label, &text, (key_x + 20, y)).map_err(draw_error)?;
                y += LINE as i32;
            }
        }
        let mut y = height as i32 - (LINE * self.notes.len() as u32) as i32 - 4;
        for note in &self.notes {
            root.draw_text(note, &text, (LEFT as i32, y)).map_err(draw_error)?;
            y += LINE as i32;
        }
        Ok(())
    }
}
