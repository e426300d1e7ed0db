//! A table of named, typed columns: one model of the tool's tabular results, written as CSV by
//! the commands and handed to Python as a dict of NumPy arrays by the bindings
//! (`crates/rotordyn-py`), keyed by the same column names.
//!
//! A column has one [`Kind`], fixed by the table's definition (not by the data), so that a
//! column is the same type whatever the rows: numbers are `f64` (written in full precision, or
//! with 7 significant digits for bulky time histories) or `i64`, flags `bool` (or an optional
//! `bool`, empty when not computed), and words strings. A missing number is an empty CSV cell
//! and NaN in Python.

use crate::output::{csv_string, num, short};

/// The type of a column, and for numbers the CSV format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `f64`, full precision (`{:e}`, round-trippable); missing values are empty cells.
    Float,
    /// `f64`, 7 significant digits (`{:.6e}`): time histories and spectra.
    Short,
    /// An integer (`i64`).
    Int,
    /// `true` / `false`.
    Bool,
    /// `true` / `false`, or empty when not known (e.g. stability not computed).
    OptBool,
    /// Text.
    Text,
}

/// One value of a row, as given to [`Table::push`].
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A number of a [`Kind::Float`] or [`Kind::Short`] column (`None`: missing).
    Float(Option<f64>),
    /// A value of a [`Kind::Int`] column.
    Int(i64),
    /// A value of a [`Kind::Bool`] (must be `Some`) or [`Kind::OptBool`] column.
    Bool(Option<bool>),
    /// A value of a [`Kind::Text`] column.
    Text(String),
}

impl Cell {
    /// A number that is always there.
    pub fn num(x: f64) -> Self {
        Cell::Float(Some(x))
    }

    /// A count.
    pub fn count(n: usize) -> Self {
        Cell::Int(i64::try_from(n).expect("count fits in i64"))
    }

    /// A flag that is always there.
    pub fn flag(b: bool) -> Self {
        Cell::Bool(Some(b))
    }

    /// A word.
    pub fn text(s: impl Into<String>) -> Self {
        Cell::Text(s.into())
    }
}

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// [`Kind::Float`] or [`Kind::Short`].
    Float(Vec<Option<f64>>),
    /// [`Kind::Int`].
    Int(Vec<i64>),
    /// [`Kind::Bool`].
    Bool(Vec<bool>),
    /// [`Kind::OptBool`].
    OptBool(Vec<Option<bool>>),
    /// [`Kind::Text`].
    Text(Vec<String>),
}

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The CSV header of the column.
    pub name: String,
    /// Its type and number format.
    pub kind: Kind,
    /// Its values, one per row.
    pub values: Values,
}

impl Column {
    /// The CSV text of row `i`.
    fn text(&self, i: usize) -> String {
        match &self.values {
            Values::Float(v) => match (v[i], self.kind) {
                (None, _) => String::new(),
                (Some(x), Kind::Short) => short(x),
                (Some(x), _) => num(x),
            },
            Values::Int(v) => v[i].to_string(),
            Values::Bool(v) => v[i].to_string(),
            Values::OptBool(v) => v[i].map_or(String::new(), |b| b.to_string()),
            Values::Text(v) => v[i].clone(),
        }
    }
}

/// Named, typed columns of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    columns: Vec<Column>,
    rows: usize,
}

impl Table {
    /// An empty table with these columns (`header[i]` of kind `kinds[i]`).
    ///
    /// # Panics
    ///
    /// When `header` and `kinds` differ in length (a programmer error).
    pub fn new(header: &[&str], kinds: &[Kind]) -> Self {
        assert_eq!(header.len(), kinds.len(), "one kind per column");
        let columns = header
            .iter()
            .zip(kinds)
            .map(|(name, &kind)| Column {
                name: name.to_string(),
                kind,
                values: match kind {
                    Kind::Float | Kind::Short => Values::Float(Vec::new()),
                    Kind::Int => Values::Int(Vec::new()),
                    Kind::Bool => Values::Bool(Vec::new()),
                    Kind::OptBool => Values::OptBool(Vec::new()),
                    Kind::Text => Values::Text(Vec::new()),
                },
            })
            .collect();
        Table { columns, rows: 0 }
    }

    /// Appends one row, a cell per column in order.
    ///
    /// # Panics
    ///
    /// When the row has the wrong length or a cell does not fit its column's kind (a
    /// programmer error).
    pub fn push(&mut self, row: Vec<Cell>) {
        assert_eq!(row.len(), self.columns.len(), "one cell per column");
        for (col, cell) in self.columns.iter_mut().zip(row) {
            match (&mut col.values, cell) {
                (Values::Float(v), Cell::Float(x)) => v.push(x),
                (Values::Int(v), Cell::Int(x)) => v.push(x),
                (Values::Bool(v), Cell::Bool(Some(b))) => v.push(b),
                (Values::OptBool(v), Cell::Bool(b)) => v.push(b),
                (Values::Text(v), Cell::Text(s)) => v.push(s),
                (_, cell) => panic!(
                    "column `{}` of kind {:?} cannot hold {cell:?}",
                    col.name, col.kind
                ),
            }
        }
        self.rows += 1;
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The columns in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The column names (the CSV header).
    pub fn header(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// Row `i` as CSV cells.
    pub fn row_text(&self, i: usize) -> Vec<String> {
        assert!(i < self.rows, "row {i} of {}", self.rows);
        self.columns.iter().map(|c| c.text(i)).collect()
    }

    /// Every row as CSV cells.
    pub fn rows_text(&self) -> Vec<Vec<String>> {
        (0..self.rows).map(|i| self.row_text(i)).collect()
    }

    /// The CSV text: the header, then every row.
    ///
    /// # Errors
    ///
    /// From the CSV writer (not expected for in-memory text).
    pub fn to_csv(&self) -> anyhow::Result<String> {
        csv_string(&self.header(), &self.rows_text())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::new(
            &["name", "n", "x", "y", "ok", "stable"],
            &[
                Kind::Text,
                Kind::Int,
                Kind::Float,
                Kind::Short,
                Kind::Bool,
                Kind::OptBool,
            ],
        );
        t.push(vec![
            Cell::text("up"),
            Cell::count(3),
            Cell::num(0.1),
            Cell::num(1.0 / 3.0),
            Cell::flag(true),
            Cell::Bool(None),
        ]);
        t.push(vec![
            Cell::text("a, b"),
            Cell::Int(-2),
            Cell::Float(None),
            Cell::num(f64::NAN),
            Cell::flag(false),
            Cell::Bool(Some(false)),
        ]);
        t
    }

    #[test]
    fn csv_is_the_tools_format() {
        let csv = sample().to_csv().unwrap();
        assert_eq!(
            csv,
            "name,n,x,y,ok,stable\nup,3,1e-1,3.333333e-1,true,\n\"a, b\",-2,,NaN,false,false\n"
        );
    }

    #[test]
    fn cells_match_the_old_writers() {
        // the commands' writers used `num`, `short` and `to_string` cell by cell
        let t = sample();
        assert_eq!(
            t.row_text(0),
            vec!["up", "3", &num(0.1), &short(1.0 / 3.0), "true", ""]
        );
        assert_eq!(t.len(), 2);
        assert_eq!(t.header(), vec!["name", "n", "x", "y", "ok", "stable"]);
        assert_eq!(
            t.column("x").unwrap().values,
            Values::Float(vec![Some(0.1), None])
        );
    }

    #[test]
    #[should_panic(expected = "cannot hold")]
    fn a_cell_of_the_wrong_kind_is_a_programmer_error() {
        let mut t = Table::new(&["n"], &[Kind::Int]);
        t.push(vec![Cell::num(1.0)]);
    }

    #[test]
    #[should_panic(expected = "cannot hold")]
    fn a_missing_flag_needs_an_optional_column() {
        let mut t = Table::new(&["ok"], &[Kind::Bool]);
        t.push(vec![Cell::Bool(None)]);
    }
}
