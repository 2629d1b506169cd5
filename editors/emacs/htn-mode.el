;;; htn-mode.el --- Major mode for htnc's .htn files  -*- lexical-binding: t; -*-

;; Version: 0.1.0
;; Package-Requires: ((emacs "25.1"))
;; Keywords: languages

;;; Commentary:

;; Highlighting for htnc's SHOP-style domain and problem files: definition keywords,
;; task-network and condition keywords, variables (`?x', ignorable `?_x'), primitive task
;; names (`!name'), numbers, strings, `;' and nested `#| |#' comments.  Indentation and
;; comments come from `lisp-mode'.

;;; Code:

(require 'lisp-mode)

(defgroup htn nil
  "Editing htnc's .htn files."
  :group 'languages)

(defvar htn-mode-syntax-table
  (let ((table (make-syntax-table lisp-mode-syntax-table)))
    ;; `?x' is a variable, not a character literal: `?' is part of the symbol.
    (modify-syntax-entry ?? "_" table)
    table)
  "Syntax table for `htn-mode'.")

(defun htn-mode--words (words)
  "A regexp matching any of WORDS as a whole symbol."
  (regexp-opt words 'symbols))

(defconst htn-mode-font-lock-keywords
  `((,(htn-mode--words '("defdomain" "defproblem" ":operator" ":method" ":-")) 1 font-lock-keyword-face)
    (,(htn-mode--words '(":ordered" ":unordered")) 1 font-lock-builtin-face)
    (,(htn-mode--words '("and" "or" "not" "imply" "forall" "equal" "=" "assign" "bound" "call" "eval")) 1 font-lock-builtin-face)
    (,(htn-mode--words '("nil")) 1 font-lock-constant-face)
    ("\\_<\\?_\\(?:\\sw\\|\\s_\\)*" 0 font-lock-comment-face)
    ("\\_<\\?\\(?:\\sw\\|\\s_\\)*" 0 font-lock-variable-name-face)
    ("\\_<!\\(?:\\sw\\|\\s_\\)+" 0 font-lock-function-name-face)
    ("\\_<[+-]?[0-9]+\\(?:\\.[0-9]+\\)?\\(?:[eE][+-]?[0-9]+\\)?\\_>" 0 font-lock-constant-face))
  "Highlighting for `htn-mode'.")

;;;###autoload
(define-derived-mode htn-mode lisp-mode "HTN"
  "Major mode for htnc's .htn domain and problem files."
  :syntax-table htn-mode-syntax-table
  ;; Symbols are case-insensitive, so are the keywords.
  (setq-local font-lock-defaults '(htn-mode-font-lock-keywords nil t)))

;;;###autoload
(add-to-list 'auto-mode-alist '("\\.htn\\'" . htn-mode))

(provide 'htn-mode)
;;; htn-mode.el ends here
