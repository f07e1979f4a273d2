//! Matrices of categorical cells, one row per item and one column per question (readings × claims, claims ×
//! readings), with row labels or categorical strips beside the rows that show what each row is (its robust law,
//! its Ω, …), a key and notes; a yes/no matrix is the two-category case.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::text::text_width;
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

/// A yes/no matrix: a [`CategoryMatrix`] of the two categories "holds" and "does not hold".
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

impl YesNoMatrix {
    /// The same matrix as categories: `holds` (green) and `does not hold` (light grey).
    pub fn to_categories(&self) -> CategoryMatrix {
        CategoryMatrix {
            title: self.title.clone(),
            columns: self.columns.clone(),
            column_key: self.column_key.clone(),
            row_labels: vec![],
            categories: vec![("holds".into(), YES), ("does not hold".into(), NO)],
            cells: self.rows.iter().map(|row| row.iter().map(|&yes| if yes { 0 } else { 1 }).collect()).collect(),
            strips: self.strips.clone(),
            notes: self.notes.clone(),
        }
    }
}

impl Figure for YesNoMatrix {
    fn size(&self) -> (u32, u32) {
        self.to_categories().size()
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.to_categories().draw(root)
    }
}

/// A matrix of categorical cells, one row per item and one column per question, with optional row labels,
/// categorical strips beside the rows and a key of the cells' categories, the columns and the strips.
#[derive(Debug, Clone, PartialEq)]
pub struct CategoryMatrix {
    /// The title.
    pub title: String,
    /// Column headers (`a`, `b`, … or short keywords).
    pub columns: Vec<String>,
    /// What each column means, one line each, drawn in the key.
    pub column_key: Vec<String>,
    /// A label left of each row; none drawn when empty.
    pub row_labels: Vec<String>,
    /// The cells' categories `(label, colour)`, in the order of the key.
    pub categories: Vec<(String, RGBColor)>,
    /// The cells, row after row (`cells[r][c]`, an index into `categories`; an index past them draws black).
    pub cells: Vec<Vec<usize>>,
    /// Strips drawn left of the cells.
    pub strips: Vec<Strip>,
    /// Lines of text under the matrix.
    pub notes: Vec<String>,
}

/// Green: holds, reproduces.
pub const YES: RGBColor = RGBColor(0, 109, 44);
/// Light grey: does not hold.
pub const NO: RGBColor = RGBColor(232, 232, 232);
const TITLE: u32 = 44;
const HEADER: u32 = 34;
const CELL_WIDTH: u32 = 34;
const STRIP_WIDTH: u32 = 58;
const LINE: u32 = 20;
const LEFT: u32 = 16;
const FONT_SIZE: u32 = 15;
/// The rows' height when they carry labels.
const LABELLED_ROW: u32 = 26;

impl CategoryMatrix {
    fn row_height(&self) -> u32 {
        if !self.row_labels.is_empty() {
            return LABELLED_ROW;
        }
        match self.cells.len() {
            0..=40 => 14,
            41..=120 => 6,
            _ => 3,
        }
    }

    fn key_lines(&self) -> usize {
        self.categories.len()
            + self.column_key.len()
            + self.strips.iter().map(|s| s.categories.len() + 2).sum::<usize>()
    }

    /// The width of the row labels' column (0 without labels).
    fn label_width(&self) -> u32 {
        match self.row_labels.iter().map(|l| text_width(l, FONT_SIZE)).max() {
            Some(widest) if widest > 0 => widest + 12,
            _ => 0,
        }
    }

    /// The key's width: its widest line (a swatch and its label, a column's meaning, a strip's name).
    fn key_width(&self) -> u32 {
        let swatched = self.categories.iter().chain(self.strips.iter().flat_map(|s| &s.categories));
        let swatches = swatched.map(|(name, _)| 20 + text_width(name, FONT_SIZE));
        let lines = self.column_key.iter().map(|line| text_width(line, FONT_SIZE));
        let strips = self.strips.iter().map(|s| text_width(&format!("{}:", s.name), FONT_SIZE));
        swatches.chain(lines).chain(strips).max().unwrap_or(0) + 16
    }

    /// A column's width: wide enough for its header.
    fn column_width(&self) -> u32 {
        let widest = self.columns.iter().map(|c| text_width(c, FONT_SIZE)).max().unwrap_or(0);
        CELL_WIDTH.max(widest + 10)
    }
}

impl Figure for CategoryMatrix {
    fn size(&self) -> (u32, u32) {
        let matrix_width = LEFT
            + self.label_width()
            + STRIP_WIDTH * self.strips.len() as u32
            + self.column_width() * self.columns.len() as u32;
        let body = (self.row_height() * self.cells.len() as u32).max(LINE * self.key_lines() as u32);
        let notes = LINE * self.notes.len() as u32 + 16;
        let notes_width = self.notes.iter().map(|n| LEFT + text_width(n, FONT_SIZE) + 16).max().unwrap_or(0);
        let title_width = text_width(&self.title, 21) + 2 * LEFT;
        let width = (matrix_width + 24 + self.key_width()).max(notes_width).max(title_width);
        (width, TITLE + HEADER + body + notes)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (width, height) = self.size();
        root.fill(&WHITE).map_err(draw_error)?;
        let title = TextStyle::from((FONT, 21).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text(&self.title, &title, ((width / 2) as i32, (TITLE / 2) as i32)).map_err(draw_error)?;
        let header = TextStyle::from((FONT, FONT_SIZE).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
        let text = TextStyle::from((FONT, FONT_SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let label = TextStyle::from((FONT, FONT_SIZE).into_font()).pos(Pos::new(HPos::Right, VPos::Center));
        let top = (TITLE + HEADER) as i32;
        let row_height = self.row_height() as i32;
        let mut x = LEFT as i32 + self.label_width() as i32;
        for (r, row_label) in self.row_labels.iter().enumerate() {
            let y = top + r as i32 * row_height + row_height / 2;
            root.draw_text(row_label, &label, (x - 8, y)).map_err(draw_error)?;
        }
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
        let cell_width = self.column_width() as i32;
        // Labelled rows are tall: a white gap between them keeps each row's cells apart.
        let gap = if self.row_labels.is_empty() { 0 } else { 2 };
        for (c, column) in self.columns.iter().enumerate() {
            let left = x + c as i32 * cell_width;
            root.draw_text(column, &header, (left + cell_width / 2, top - 6)).map_err(draw_error)?;
            for (r, row) in self.cells.iter().enumerate() {
                let colour = row.get(c).and_then(|&k| self.categories.get(k)).map_or(BLACK, |k| k.1);
                let y = top + r as i32 * row_height;
                root.draw(&Rectangle::new(
                    [(left + 1, y + gap), (left + cell_width - 1, y + row_height - gap)],
                    colour.filled(),
                ))
                .map_err(draw_error)?;
            }
        }
        let mut y = top + LINE as i32 / 2;
        let key_x = x + cell_width * self.columns.len() as i32 + 24;
        let swatch = |y: i32, colour: RGBColor| Rectangle::new([(key_x, y - 6), (key_x + 14, y + 6)], colour.filled());
        for (name, colour) in &self.categories {
            root.draw(&swatch(y, *colour)).map_err(draw_error)?;
            root.draw_text(name, &text, (key_x + 20, y)).map_err(draw_error)?;
            y += LINE as i32;
        }
        for line in &self.column_key {
            root.draw_text(line, &text, (key_x, y)).map_err(draw_error)?;
            y += LINE as i32;
        }
        for strip in &self.strips {
            y += LINE as i32 / 2;
            root.draw_text(&format!("{}:", strip.name), &text, (key_x, y)).map_err(draw_error)?;
            y += LINE as i32;
            for (name, colour) in &strip.categories {
                root.draw(&swatch(y, *colour)).map_err(draw_error)?;
                root.draw_text(name, &text, (key_x + 20, y)).map_err(draw_error)?;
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
