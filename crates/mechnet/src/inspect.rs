//! A program as an editor sees it: compiled as far as it goes, every declaration and every
//! resolved use of its name, so that a half-written file still answers where a name is
//! declared and what a network reduces to.

use mechnet_network::{NameUse, Parameter};
use mechnet_syntax::{Diagnostic, Span, ast};

use crate::{CompileOptions, CompiledNetwork, Module, Program};

/// What [`inspect`] found.
pub struct Inspection {
    /// Every diagnostic of reading, parsing, lowering and building, errors and warnings, in
    /// source order.
    pub diagnostics: Vec<Diagnostic>,
    /// Every use of a declared name that resolved, in source order.
    pub uses: Vec<NameUse>,
    /// The module, when the program compiled.
    pub module: Option<Module>,
    /// The program's declarations, in source order (imported files' first).
    pub items: Vec<ast::Item>,
    /// Its `import` lines.
    pub imports: Vec<ast::Import>,
    /// Every file it read, each at its range of span offsets.
    pub sources: crate::Sources,
    /// When it failed: the parameters that resolved and the networks that reduced.
    partial: (Vec<Parameter>, Vec<CompiledNetwork>),
}

/// Compiles `program` as far as it goes ([`crate::compile_program`]'s stages, run once).
pub fn inspect(program: &Program, options: &CompileOptions) -> Inspection {
    let built = crate::build(program, options);
    let (module, diagnostics) = match built.module {
        Ok(m) => {
            let warnings = m.warnings.clone();
            (Some(m), warnings)
        }
        Err(d) => (None, d),
    };
    Inspection {
        diagnostics,
        uses: built.uses,
        module,
        items: program.tree.items.clone(),
        imports: program.tree.imports.clone(),
        sources: program.sources.clone(),
        partial: built.partial.unwrap_or_default(),
    }
}

impl Inspection {
    /// The parameters that resolved.
    pub fn parameters(&self) -> &[Parameter] {
        self.module.as_ref().map_or(&self.partial.0, Module::parameters)
    }

    /// The networks that reduced.
    pub fn networks(&self) -> &[CompiledNetwork] {
        self.module.as_ref().map_or(&self.partial.1, Module::networks)
    }

    /// The declaration whose name stands at `offset` or whose use does: its name's span.
    pub fn declaration_at(&self, offset: u32) -> Option<Span> {
        let within = |s: Span| s.start <= offset && offset <= s.end;
        if let Some(item) = self.items.iter().find(|i| within(i.name().span)) {
            return Some(item.name().span);
        }
        let i = self.uses.partition_point(|u| u.at.end < offset);
        self.uses[i..].iter().take_while(|u| u.at.start <= offset).find(|u| within(u.at)).map(|u| u.declaration)
    }

    /// The item declared with the name at `declaration`.
    pub fn item(&self, declaration: Span) -> Option<&ast::Item> {
        self.items.iter().find(|i| i.name().span == declaration)
    }

    /// Every occurrence of the name declared at `declaration`: the declaration first, then
    /// its uses in source order.
    pub fn occurrences(&self, declaration: Span) -> Vec<Span> {
        std::iter::once(declaration)
            .chain(self.uses.iter().filter(|u| u.declaration == declaration).map(|u| u.at))
            .collect()
    }
}
