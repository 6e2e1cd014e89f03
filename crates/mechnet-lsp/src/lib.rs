//! The mechnet language server: the compiler's stages behind the Language Server Protocol.
//!
//! [`World`] holds the open documents and what compiling each one found ([`mechnet::inspect()`]);
//! every request is answered from that, so the server never compiles twice for one change.
//! [`serve`] runs the protocol over a connection (standard input and output for
//! `mechnet lsp`). Positions are UTF-16 columns, as the protocol counts by default.

mod complete;
mod hover;
mod navigate;
mod position;
mod server;
mod world;

pub use position::LineIndex;
pub use server::{ServeError, serve, stdio};
pub use world::{Reader, World};
