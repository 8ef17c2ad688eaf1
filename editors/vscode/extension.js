// Starts `hgsim lsp` (the language server built into the hgsim binary) for .hgs files.
// The binary is `hgsim` on PATH unless the setting `hgsim.path` names another.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("hgsim").get("path") || "hgsim";
  const server = { command, args: ["lsp"] };
  client = new LanguageClient(
    "hgsim",
    "hgsim language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "hgs" }, { scheme: "untitled", language: "hgs" }] }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
