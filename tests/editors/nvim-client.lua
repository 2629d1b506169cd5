-- Neovim as an independent LSP client of `htnc lsp` (tests/lsp_nvim.rs drives it headless).
-- Opens HTNC_FILE, attaches a client running `HTNC_BIN lsp`, waits for the diagnostics, asks
-- for a hover at HTNC_HOVER and a definition at HTNC_DEFINITION ("line,column", 0-based),
-- and writes what came back to HTNC_OUT as JSON. Written for Neovim 0.7 (Debian 12) and later.
local env = function(name) return assert(os.getenv(name), name .. " is not set") end
local file, out = env("HTNC_FILE"), env("HTNC_OUT")
local function position(name)
  local line, col = env(name):match("(%d+),(%d+)")
  return { line = tonumber(line), character = tonumber(col) }
end

vim.cmd("edit " .. vim.fn.fnameescape(file))
local buf = vim.api.nvim_get_current_buf()
local root = vim.fn.fnamemodify(file, ":p:h")
local client = vim.lsp.start_client({
  name = "htnc",
  cmd = { env("HTNC_BIN"), "lsp" },
  root_dir = root,
  workspace_folders = { { uri = vim.uri_from_fname(root), name = "root" } },
})
vim.lsp.buf_attach_client(buf, client)

local result = { diagnostics = {} }
result.published = vim.wait(30000, function() return #vim.diagnostic.get(buf) > 0 end, 20)
for _, d in ipairs(vim.diagnostic.get(buf)) do
  local lsp = d.user_data and d.user_data.lsp or {}
  table.insert(result.diagnostics, { line = d.lnum, col = d.col, message = d.message, code = d.code or lsp.code })
end

local function ask(method, at)
  local params = { textDocument = { uri = vim.uri_from_bufnr(buf) }, position = position(at) }
  local replies = vim.lsp.buf_request_sync(buf, method, params, 20000) or {}
  for _, reply in pairs(replies) do
    return reply.result or { error = reply.error }
  end
  return { error = "no reply" }
end
result.hover = ask("textDocument/hover", "HTNC_HOVER")
result.definition = ask("textDocument/definition", "HTNC_DEFINITION")

vim.fn.writefile({ vim.fn.json_encode(result) }, out)
vim.lsp.stop_client(client)
vim.wait(2000, function() return vim.lsp.client_is_stopped(client) end, 20)
vim.cmd("qall!")
