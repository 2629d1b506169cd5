// Starts `htnc lsp` (setting `htnc.path`) for .htn files and stops it with the extension.
import * as vscode from "vscode";
import { LanguageClient, LanguageClientOptions, ServerOptions } from "vscode-languageclient/node";

let client: LanguageClient | undefined;

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  const command = vscode.workspace.getConfiguration("htnc").get<string>("path", "htnc");
  const server: ServerOptions = { command, args: ["lsp"] };
  const options: LanguageClientOptions = {
    documentSelector: [{ scheme: "file", language: "htn" }],
    synchronize: { fileEvents: vscode.workspace.createFileSystemWatcher("**/*.htn") },
  };
  client = new LanguageClient("htnc", "htnc language server", server, options);
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration("htnc.path") && client) {
        await client.stop();
        client = new LanguageClient("htnc", "htnc language server", {
          command: vscode.workspace.getConfiguration("htnc").get<string>("path", "htnc"),
          args: ["lsp"],
        }, options);
        await client.start();
      }
    }),
  );
  try {
    await client.start();
  } catch (e) {
    vscode.window.showErrorMessage(`htnc: cannot start \`${command} lsp\` (set htnc.path): ${e}`);
  }
}

export async function deactivate(): Promise<void> {
  await client?.stop();
}
