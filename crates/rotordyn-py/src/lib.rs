use pyo3::prelude::*;

#[pymodule]
fn _rotordyn(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
