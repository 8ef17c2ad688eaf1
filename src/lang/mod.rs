//! The `.hgs` language: grammar binding, spanned syntax tree, lowering into [`crate::model`]
//! with diagnostics, and map files.

pub mod movingai;
