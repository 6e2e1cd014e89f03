// Starts `mechnet lsp` for .mnet files: the server does the work, this only connects it.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("mechnet").get("server.path", "mechnet");
  const server = { command, args: ["lsp"], transport: TransportKind.stdio };
  client = new LanguageClient(
    "mechnet",
    "mechnet",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "mnet" }, { scheme: "untitled", language: "mnet" }] }
  );
  context.subscriptions.push({ dispose: () => client && client.stop() });
  return client.start().catch((e) => {
    vscode.window.showErrorMessage(
      `mechnet: cannot start \`${command} lsp\` (${e.message}). Install it with ` +
        "`cargo install --path crates/mechnet-cli`, or set mechnet.server.path."
    );
  });
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
