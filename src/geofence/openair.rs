//! OpenAir importer.
pub fn parse(_text: &str, _file: &str) -> crate::Result<Vec<serde_json::Value>> {
    Err(crate::Error::Internal("not yet".into()))
}
