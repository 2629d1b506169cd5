" Vim syntax file for htnc's .htn domain and problem files (SHOP-style s-expressions).

if exists("b:current_syntax")
  finish
endif

" Symbols are case-insensitive and may hold - : = ! ? * + / < > .
syntax case ignore
syntax iskeyword @,48-57,_,192-255,33,42,43,45-47,58,60-63

syntax keyword htnDefine defdomain defproblem :operator :method :-
syntax keyword htnNetwork :ordered :unordered
syntax keyword htnLogic and or not imply forall equal = assign bound call eval
syntax keyword htnConstant nil

syntax match htnIgnored "?_\k*"
syntax match htnVariable "?\(_\)\@!\k*"
syntax match htnPrimitive "!\k\+"
syntax match htnNumber "\(^\|[[:space:]()]\)\@<=[+-]\=\d\+\(\.\d\+\)\=\([eE][+-]\=\d\+\)\=\([[:space:]()\";]\|$\)\@="
syntax region htnString start=+"+ skip=+\\.+ end=+"+
syntax match htnComment ";.*$" contains=@Spell
syntax region htnBlockComment start="#|" end="|#" contains=htnBlockComment,@Spell

highlight default link htnDefine Statement
highlight default link htnNetwork Keyword
highlight default link htnLogic Operator
highlight default link htnConstant Constant
highlight default link htnVariable Identifier
highlight default link htnIgnored Comment
highlight default link htnPrimitive Function
highlight default link htnNumber Number
highlight default link htnString String
highlight default link htnComment Comment
highlight default link htnBlockComment Comment

let b:current_syntax = "htn"
