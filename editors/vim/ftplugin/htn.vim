" htnc's .htn files are s-expressions: Lisp indentation, `;` comments.
if exists("b:did_ftplugin")
  finish
endif
let b:did_ftplugin = 1

setlocal lisp
setlocal commentstring=;\ %s
setlocal comments=:;;;,:;;,:;
setlocal iskeyword=@,48-57,_,192-255,33,42,43,45-47,58,60-63

let b:undo_ftplugin = "setlocal lisp< commentstring< comments< iskeyword<"
